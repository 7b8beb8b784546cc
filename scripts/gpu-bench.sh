#!/usr/bin/env bash
# The GPU benchmark, as one script for a machine with a real GPU (the `device` tool):
# builds the release binary, checks the backends agree, and prints particle-steps per
# second per backend for the 171k dam break (when shared/bench is present) and for a
# 3-D dam break of about 4 million particles. Output goes to $OUT (or ./out/gpu-bench).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/gpu-bench}"
mkdir -p "$out"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
{
  nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>/dev/null || true
  cargo build --release 2>&1 | tail -1
  HYDROELASTIC_REQUIRE_GPU=1 cargo test --release -p fluid-sph --test gpu -- --nocapture 2>&1 \
    | grep -E "adapter|difference|test result" || true
  bench=""
  for p in ../shared/bench/dambreak-171k-particles.csv.gz shared/bench/dambreak-171k-particles.csv.gz; do
    [ -f "$p" ] && bench="$p" && break
  done
  if [ -n "$bench" ]; then
    ./target/release/hydroelastic bench dam-break --particles "$bench" --backend cpu,gpu,gpu-pairs
  else
    echo "no shared/bench particle file here: skipping the 171k dam break"
  fi
  ./target/release/hydroelastic bench large --particles 4000000 --steps 10 --backend cpu,gpu,gpu-pairs
} 2>&1 | tee "$out/gpu-bench.txt"
