#!/usr/bin/env bash
# Independent check of hexapod-cpg's MJCF export, mass matrix and forward dynamics against
# MuJoCo (see README.md). Creates a Python venv with MuJoCo from PyPI, exports our models
# (MJCF) and states, compares. Exit status non-zero on any relative error > 1e-11.
#
#   bench/peers/mujoco/run.sh [states per model] [--timing | --walk]
#
# --timing also prints MuJoCo's time per mj_step on each exported tree (no contacts; not for
# CI). --walk instead runs the walking robot in MuJoCo (walk.py: ground, foot contacts, hip
# servos, our CPG's targets) at several timesteps: its convergence and cost (not for CI). MUJOCO_VENV selects the venv directory (default target/peers/mujoco-venv; reused when
# it already has MuJoCo).
set -euo pipefail
cd "$(dirname "$0")/../../.."
states="${1:-16}"
venv="${MUJOCO_VENV:-target/peers/mujoco-venv}"
out="target/peers/mujoco"
mkdir -p "$out"
if ! "$venv/bin/python" -c 'import mujoco, numpy' >/dev/null 2>&1; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check 'mujoco==4.1.0' numpy
fi
if [ "${2:-}" = "--walk" ]; then
  cargo run --quiet --release -p hexapod-cpg --example mujoco_walk_export -- "$out/walk.json" 1.2
  exec "$venv/bin/python" bench/peers/mujoco/walk.py "$out/walk.json" 0.6
fi
cargo run --quiet -p hexapod-cpg --example mujoco_export -- "$out/ours.json" "$states"
"$venv/bin/python" bench/peers/mujoco/compare.py ${2:+"$2"} "$out/ours.json"
