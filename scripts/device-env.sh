# Sourced by the scripts run on a lent device machine (gpu-bench.sh,
# gpu-radiation-convergence.sh): a runtime folder for wgpu, the Vulkan loader carried in
# .gl/ (scripts/gpu-bench-prepare.sh downloads it), and NVIDIA's driver manifest where
# the device's image keeps it.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
if [ -d .gl ] && ls .gl/*.deb >/dev/null 2>&1; then
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
nv=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$nv" ]; then export VK_DRIVER_FILES="$nv"; fi

# The hydroelastic binary the device scripts run: .gpu-bench/hydroelastic where
# scripts/gpu-bench-prepare.sh left it, else a release build (where cargo exists).
hydroelastic_binary() {
  if [ -x .gpu-bench/hydroelastic ]; then
    echo .gpu-bench/hydroelastic
  else
    cargo build --release --bin hydroelastic >&2 2>&1 | tail -1 >&2
    echo ./target/release/hydroelastic
  fi
}
