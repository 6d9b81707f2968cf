#!/usr/bin/env bash
# janus-bem beside bempp-cl on identical meshes (docs/benchmarks.md "Beside bempp-cl"); outside CI.
#   python/benches/bempp_compare.sh [VENV_DIR] [LEVELS]
# Makes (or reuses) a virtual environment at VENV_DIR (default target/bempp-venv), installs bempp-cl
# with its numba backend from PyPI and janus_bem from python/ (maturin, the workspace's dev profile),
# and runs bempp_compare.py at LEVELS (default 1,2,3).
set -euo pipefail
cd "$(dirname "$0")/../.."
venv="$(realpath -m "${1:-target/bempp-venv}")"
levels="${2:-1,2,3}"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
py="$venv/bin/python"
"$py" -m pip install --quiet --upgrade pip
"$py" -m pip install --quiet "bempp-cl==0.4.2" numba scipy "maturin>=1.9,<2" "numpy>=2,<3"
PATH="$venv/bin:$PATH" MATURIN_PEP517_ARGS="--profile dev" CARGO_TARGET_DIR="$PWD/target" \
    "$py" -m pip install --quiet --no-build-isolation ./python
"$py" python/benches/bempp_compare.py "$levels"
