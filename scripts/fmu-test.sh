#!/usr/bin/env bash
# The FMU in FMPy, FMI 2.0 and 3.0 (issue 19): a virtual environment with FMPy, numpy and pytest from PyPI,
# then crates/rover-fmu/tests/fmpy/test_fmu.py against the release build's `rover` (whose
# build holds the FMU's library), then the speed figure of docs/performance.md.
#   ROVER_BIN=target/release/rover bash scripts/fmu-test.sh [VENV_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
rover="${ROVER_BIN:-$PWD/target/release/rover}"
venv="${1:-$(mktemp -d)/fmpy-venv}"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --upgrade pip
"$venv/bin/pip" install --quiet fmpy numpy pytest
ROVER_BIN="$rover" "$venv/bin/python" -m pytest -q crates/rover-fmu/tests/fmpy/test_fmu.py
fmu_dir=$(mktemp -d)
trap 'rm -rf "$fmu_dir"' EXIT
for version in 2 3; do
  "$rover" fmu straight-line --fmi "$version" --out "$fmu_dir/straight-line-fmi$version.fmu" --quiet
  echo -n "FMI $version: "
  "$venv/bin/python" crates/rover-fmu/tests/fmpy/bench_fmu.py "$fmu_dir/straight-line-fmi$version.fmu" 5
done
