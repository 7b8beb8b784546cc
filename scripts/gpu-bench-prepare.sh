#!/usr/bin/env bash
# Prepares, on this machine, what scripts/gpu-bench.sh needs on a lent device machine,
# which has no Rust toolchain and reaches no network: stripped release builds of the
# `hydroelastic` binary and of the GPU test binary, the 171k bench particle file, and
# Debian's Vulkan loader packages (the device's image may lack libvulkan). They go to
# .gpu-bench/ and .gl/ (both in .gitignore), about 22 MB together.
# Then, with the device tool: carry [".gpu-bench", ".gl"], command
# "bash scripts/gpu-bench.sh", timeout_s about 540.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p .gpu-bench .gl
cargo build --release --bin hydroelastic
cp target/release/hydroelastic .gpu-bench/hydroelastic
tests=$(cargo test --release -p fluid-sph --test gpu --no-run --message-format=json 2>/dev/null |
  grep -o '"executable":"[^"]*"' | tail -n 1 | cut -d'"' -f4)
[ -x "$tests" ] || { echo "could not find the GPU test binary" >&2; exit 1; }
cp "$tests" .gpu-bench/gpu-tests
strip .gpu-bench/hydroelastic .gpu-bench/gpu-tests
for p in ../shared/bench/dambreak-171k-particles.csv.gz shared/bench/dambreak-171k-particles.csv.gz; do
  if [ -f "$p" ]; then cp "$p" .gpu-bench/; break; fi
done
# the Vulkan loader for the device's x86-64 image (as the device tool's notes describe)
mkdir -p /tmp/amd64/partial
o='-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/amd64'
# shellcheck disable=SC2086
apt-get $o update -qq && (cd .gl && apt-get $o download libvulkan1 >/dev/null) ||
  echo "warning: could not download libvulkan1; the device must have its own loader" >&2
du -sh .gpu-bench .gl
