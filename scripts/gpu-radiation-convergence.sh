#!/usr/bin/env bash
# Issue 4's open question on a machine with a real GPU (the `device` tool): does the
# heaving rectangle's force damping converge to potential flow as dx shrinks? Runs the
# built-in default case (cases/default.toml: B/T = 2, ω' = 0.8, mDBC at h = 2 dx, 4
# layers; the whole step on the GPU) at dx = T/4, T/8, T/12 and T/16, coarse to fine,
# each job under its own time limit so that what finished is kept, and prints a' and
# b' from the force and ζ/η at the wave probes against potential flow (a' 0.825,
# b' 0.213, ζ/η 0.467; shared/reference/README.md §4). Measured on 2 CPU cores
# (README, "The rectangle with mDBC at h = 2 dx"): b' 0.376 at T/4, 0.325 at T/8.
# CASE and OMEGA run another rectangle case the same way, e.g. the rounded section on
# the α = 0 scheme with shifting (whole step on the GPU too):
#   CASE=cases/heave-rectangle-bilge.toml OMEGA=1.8793 DX="0.25 0.1667 0.125"
# (its potential flow: cases/reference/heave-rectangle-bilge-r0.5.csv; ω' = 0.6 at
# T/6 would take about 3.5 h on one CPU core).
#
# The sharp section's linear loss at its bilges (README, "The sharp bilge's linear
# loss"): small amplitude on the α = 0 shifting scheme in the 5 m tank, T/8 to T/32,
# where a loss that falls as dx^(1/3), dx^(2/3), dx or dx² would fall to 0.63, 0.40,
# 0.25 or 0.06 of T/8's (ω' = 1.0; OMEGA=2.5057 for 0.8):
#   CASE=cases/heave-rectangle-shifting.toml OMEGA=3.1321 AMPLITUDE=0.025 TANK_DEPTH=5.0 \
#     DX="0.125 0.0625 0.041666666666666664 0.03125" JOB_LIMIT=200
# (on one CPU core, b' at T/6 and T/8: 0.149 and 0.152 at ω' = 1.0, in 19 and 61 minutes,
# potential flow 0.100; 0.290 and 0.260 at 0.8, in 43 and 98 minutes, potential flow 0.213.)
#
# Uses .gpu-bench/hydroelastic where scripts/gpu-bench-prepare.sh left it (carry
# [".gpu-bench", ".gl"]), else builds. Environment: DX (the spacings, default
# "0.25 0.125 0.08333333333333333 0.0625"), JOB_LIMIT (seconds a job, default 150),
# BACKEND (gpu), PERIODS (the case's), AMPLITUDE (the case's), TANK_DEPTH (the case's
# [radiation.tank] depth), CASE (cases/default.toml), OMEGA (2.5057, one of the case's
# frequencies), OUT (out/gpu-radiation-convergence).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/gpu-radiation-convergence}"
mkdir -p "$out"
# shellcheck source=scripts/device-env.sh
source scripts/device-env.sh
bin=$(hydroelastic_binary)
case="${CASE:-cases/default.toml}"
omega="${OMEGA:-2.5057}"
{
  nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>/dev/null || true
  echo "dx (m), draft/dx, particles, steps, a', b' (force), b' spread, zeta/eta at the probes (b' from the wave), job seconds"
  for dx in ${DX:-0.25 0.125 0.08333333333333333 0.0625}; do
    job="$out/dx-$dx"
    mkdir -p "$job"
    # the case without its [reference] (read relative to cases/), at this dx and length
    edits=(-e "s/^dx = 0.25$/dx = $dx/" -e '/^\[reference\]/,$d')
    if [ -n "${PERIODS:-}" ]; then edits+=(-e "s/^periods = [0-9]*$/periods = $PERIODS/"); fi
    if [ -n "${AMPLITUDE:-}" ]; then edits+=(-e "s/^amplitude = [0-9.]*$/amplitude = $AMPLITUDE/"); fi
    if [ -n "${TANK_DEPTH:-}" ]; then
      edits+=(-e "/^\[radiation.tank\]/,/^\[/s/^depth = [0-9.]*/depth = $TANK_DEPTH/")
    fi
    sed "${edits[@]}" "$case" >"$job/case.toml"
    grep -q "^dx = $dx$" "$job/case.toml" || { echo "dx not set in $job/case.toml" >&2; exit 1; }
    for set in "amplitude = ${AMPLITUDE:-}" "depth = ${TANK_DEPTH:-}"; do
      if [ -n "${set#*= }" ] && ! grep -q "^$set" "$job/case.toml"; then
        echo "$set not set in $job/case.toml" >&2
        exit 1
      fi
    done
    "$bin" check "$job/case.toml" | grep -E "^(heave-|on the GPU)"
    start=$(date +%s)
    if timeout "${JOB_LIMIT:-150}" "$bin" run "$job/case.toml" --mode heave --omega "$omega" \
      --backend "${BACKEND:-gpu}" --quiet --out "$job/run" >"$job/log.txt" 2>&1; then
      if ! command -v python3 >/dev/null; then
        echo "$dx: done in $(($(date +%s) - start)) s; no python3 here: $job/run/heave-w$omega/result.json"
        continue
      fi
      python3 - "$job/run" "$dx" "$(($(date +%s) - start))" "$omega" <<'EOF'
import json, math, sys
run, dx, secs, omega = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4]
r = json.load(open(f"{run}/heave-w{omega}/result.json"))
c = r["result"]["coefficients"][0]
rbt, s = 2000.0, math.sqrt(2.0 / 19.62)  # rho B T (kg/m), sqrt(B / 2g) (s)
# each probe's ζ/η and the damping its wave implies, ρ g² (ζ/η)² / ω³ (deep water)
waves = " ".join(f"{w['wavelengths']} λ: {w['amplitude_ratio']:.3f} "
                 f"(b' {1000.0 * 9.81 ** 2 * w['amplitude_ratio'] ** 2 / float(omega) ** 3 * s / rbt:.3f})"
                 for w in r.get("waves", []))
print(f"{dx:.4f}, {1.0 / dx:.0f}, {r['particles']} particles, {r['steps']} steps, {c['added_mass'] / rbt:.3f}, {c['damping'] * s / rbt:.3f}, "
      f"±{c['damping_spread'] * s / rbt:.3f}, {waves}, {secs}")
EOF
    else
      echo "$dx: stopped after $(($(date +%s) - start)) s (limit or error): $(tail -n 2 "$job/log.txt" | tr '\n' ' ')"
    fi
  done
} 2>&1 | tee "$out/convergence.txt"
