#!/usr/bin/env bash
# The 2-D sections' resolution study on a machine with a real GPU (the `device` tool):
# `hydroelastic validate convergence` on the GPU backend, the sharp rectangle B/T = 2
# and the section with bilges rounded to T/2 (both on the α = 0 scheme with particle
# shifting, mDBC at h = 2 dx) at small amplitude (q_a = 0.025 m, KC = 0.08), coarse to
# fine, so that what finished within the time limit is kept: every (case, dx) is a
# resumable sweep in its own folder, and a second call resumes or reads back what the
# first left. Prints the study's table (a', b', b'_w per dx, the observed orders and
# Richardson limits against potential flow) and leaves convergence.csv,
# convergence_summary.csv and the log-log plots in OUT.
#
# On the 2-core CPU machine (native 2-D, one thread) the sharp rectangle's jobs at
# ω' = 0.8 took about 4 min at T/4 and 13 min at T/8 (docs/notes/2026-12-25-native-2d.md);
# the cost grows as (T/dx)³, so T/24 and T/32 are the GPU's.
#
# Uses .gpu-bench/hydroelastic where scripts/gpu-bench-prepare.sh left it (carry
# [".gpu-bench", ".gl"]), else builds. Environment: RESOLUTION (particles across the
# draft, default "8,16,24,32"), OMEGA (ω' list, default "0.6,0.8,1.0"), AMPLITUDE
# (0.025), LIMIT (seconds for the whole study, default 540), BACKEND (gpu), OUT
# (out/gpu-convergence).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/gpu-convergence}"
mkdir -p "$out"
# shellcheck source=scripts/device-env.sh
source scripts/device-env.sh
bin=$(hydroelastic_binary)
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>/dev/null || true
status=0
timeout "${LIMIT:-540}" "$bin" --backend "${BACKEND:-gpu}" validate convergence --quiet \
  --resolution "${RESOLUTION:-8,16,24,32}" --omega "${OMEGA:-0.6,0.8,1.0}" \
  --amplitude "${AMPLITUDE:-0.025}" --out "$out" | tee "$out/study.txt" || status=$?
if [ "$status" = 124 ]; then
  echo "the time limit ended the study; run the script again to resume it (finished jobs are read back)"
fi
# what finished, job by job, from each job's result.json
find "$out" -name result.json -path '*heave-w*' | sort | while read -r r; do
  echo "$r: $(grep -o '"added_mass": [0-9.e+-]*' "$r" | head -1), $(grep -o '"damping": [0-9.e+-]*' "$r" | head -1)"
done
exit "$status"
