#!/usr/bin/env bash
# The GPU benchmark, as one script for a machine with a real GPU (the `device` tool):
# checks the backends agree (the GPU test binary), then prints particle-steps per
# second per backend — cpu, gpu (the whole step on the GPU) and gpu-pairs (only the
# pair terms there) — for the 171k dam break of shared/bench and for a 3-D dam break of
# about 4 million particles, with GPU bytes per particle and the GPU time per stage from
# timestamps, and the 4 million on the GPU again with particle shifting and its
# correction. On a device machine without Rust or network it runs what
# scripts/gpu-bench-prepare.sh left in .gpu-bench/ and .gl/ (carry both); elsewhere it
# builds. Output goes to $OUT (or ./out/gpu-bench).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/gpu-bench}"
mkdir -p "$out"
# shellcheck source=scripts/device-env.sh
source scripts/device-env.sh
{
  nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>/dev/null || true
  if [ -x .gpu-bench/hydroelastic ]; then
    bin=.gpu-bench/hydroelastic
    run_tests() { HYDROELASTIC_REQUIRE_GPU=1 .gpu-bench/gpu-tests --nocapture --test-threads 1; }
  else
    cargo build --release 2>&1 | tail -1
    bin=./target/release/hydroelastic
    run_tests() { HYDROELASTIC_REQUIRE_GPU=1 cargo test --release -p fluid-sph --test gpu -- --nocapture; }
  fi
  run_tests 2>&1 | grep -E "adapter|difference|test result|panicked" || true
  bench=""
  for p in .gpu-bench/dambreak-171k-particles.csv.gz ../shared/bench/dambreak-171k-particles.csv.gz shared/bench/dambreak-171k-particles.csv.gz; do
    [ -f "$p" ] && bench="$p" && break
  done
  if [ -n "$bench" ]; then
    "$bin" bench dam-break --particles "$bench" --backend cpu,gpu,gpu-pairs
  else
    echo "no bench particle file here: skipping the 171k dam break"
  fi
  "$bin" bench large --particles 4000000 --steps 10 --backend cpu,gpu,gpu-pairs
  # particle shifting's cost on the GPU whole step (the radiation cases' alpha = 0 scheme)
  "$bin" bench large --particles 4000000 --steps 10 --backend gpu --shifting 2 --shifting-correction
} 2>&1 | tee "$out/gpu-bench.txt"
