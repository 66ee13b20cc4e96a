#!/usr/bin/env bash
# Peer benchmark: how fast L2F ("Learning to Fly", PyPI package l2f 2.0.18,
# rl-tools' C++ quadrotor simulator behind pybind11) steps a batch of
# quadrotors on ONE thread, in vehicle-steps per second and ns per
# vehicle-step, for comparison with Tiltlab's batched simulator
# (crates/physics/src/batch.rs). One "step" is L2F's `vectorN.step` for each vehicle:
# action mapping to RPM set-points, one RK4 step (4 derivative evaluations,
# first-order motor model integrated too) at dt = 0.01 s in float32, then the
# post-integration (quaternion normalisation, clamps, action-history ring
# buffer); no observation, reward or termination check. Details and caveats:
# the docstring of scripts/l2f_bench.py.
#
# L2F is NOT a dependency of Tiltlab: nothing in the build, the tests or CI
# uses it. This script installs it into a virtual environment OUTSIDE the
# repository (default ~/.cache/tiltlab-l2f-venv, override with L2F_VENV) and
# leaves the repository untouched.
#
# L2F is published as an sdist only: pip compiles it here with g++ (its
# setup.py uses -Ofast -march=native -fopenmp; one large translation unit,
# about 2 minutes on one core here; the install runs under `nice`). Needs python3
# with venv, g++ and PyPI. Build tools are pinned for reproducibility.
#
# Usage: scripts/l2f_bench.sh [arguments for l2f_bench.py]
#   e.g. scripts/l2f_bench.sh (defaults: --batch 64,1024,8192 --runs 5
#   --min-seconds 2); scripts/l2f_bench.sh --batch 1024 --no-single
# Runs pinned to one thread: OMP_NUM_THREADS=1 (L2F's batched calls are
# `#pragma omp parallel for` loops) and `taskset -c 0` where it exists.
set -euo pipefail
cd "$(dirname "$0")/.."

L2F_VERSION=2.0.18
VENV="${L2F_VENV:-$HOME/.cache/tiltlab-l2f-venv}"
PY="$VENV/bin/python"
PYTHON="${PYTHON:-python3}"

case "$VENV" in
  "$PWD"|"$PWD"/*) echo "L2F_VENV must be outside the repository ($PWD)" >&2; exit 2 ;;
esac

have_l2f() {
  [ -x "$PY" ] && "$PY" - "$L2F_VERSION" <<'EOF' >/dev/null 2>&1
import sys, importlib.metadata as m
assert m.version("l2f") == sys.argv[1]
import numpy, l2f, l2f.interface  # the compiled extension loads
EOF
}

if ! have_l2f; then
  echo "== setting up $VENV (l2f $L2F_VERSION, built from the sdist)" >&2
  [ -x "$PY" ] || "$PYTHON" -m venv "$VENV"
  # numpy at run time (pybind11's numpy arrays); setuptools + pybind11 to
  # build: installed first and used with --no-build-isolation so that the
  # pybind11 the extension is compiled against is pinned too.
  "$PY" -m pip install --quiet "numpy==2.2.6" "setuptools==80.9.0" "pybind11==2.13.6"
  nice -n 19 "$PY" -m pip install --no-build-isolation "l2f==$L2F_VERSION"
  have_l2f || { echo "l2f $L2F_VERSION did not install into $VENV" >&2; exit 1; }
fi

export OMP_NUM_THREADS=1 OMP_DYNAMIC=false OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
PIN=()
if command -v taskset >/dev/null 2>&1; then PIN=(taskset -c 0); fi
echo "== uptime: $(uptime)" >&2
exec "${PIN[@]}" "$PY" scripts/l2f_bench.py "$@"
