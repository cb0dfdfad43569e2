#!/usr/bin/env bash
# Every test of softgrip: the C++ suite under CTest, then the Python suite under pytest.
# Assumes the dependencies are installed (.ci/run installs them on a fresh machine).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${SOFTGRIP_JOBS:-2}"

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSOFTGRIP_BUILD_TESTS=ON
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

python -m pip install -q ".[test]"
python -m pytest -q tests/python
