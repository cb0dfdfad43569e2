#!/usr/bin/env bash
# Every test of softgrip: the C++ suite under CTest, then the Python suite under pytest.
# Assumes the dependencies are installed (.ci/run installs them on a fresh machine).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${SOFTGRIP_JOBS:-2}"

# The short-function rule: no C++ function over 80 lines (the same lengths lizard reports).
python scripts/check_function_length.py cpp bindings apps bench

# The CTest build hides the system toml++ (scripts/install_deps.sh installs Debian's) from
# CMake, so the rig apps and their tests are built from the copy vendored in
# third_party/tomlplusplus, the one a fresh machine's `pip install .` uses; the check below
# fails the run if that path ever stops being taken.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSOFTGRIP_BUILD_TESTS=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_tomlplusplus=ON
if ! grep -qx 'SOFTGRIP_TOMLPLUSPLUS:INTERNAL=vendored' build/CMakeCache.txt; then
  echo "run_tests.sh: the CTest build does not use the vendored toml++ ($(grep '^SOFTGRIP_TOMLPLUSPLUS' build/CMakeCache.txt || echo 'SOFTGRIP_TOMLPLUSPLUS unset: apps skipped?'))" >&2
  exit 1
fi
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

# The wire-protocol decoder's 2 x 10^6-frame mutation test again, under AddressSanitizer and
# UBSan (a separate build of the io layer only; ~1 min).
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSOFTGRIP_SANITIZE=ON \
  -DSOFTGRIP_BUILD_TESTS=ON -DSOFTGRIP_BUILD_APPS=OFF -DSOFTGRIP_BUILD_BENCH=OFF
cmake --build build-asan -j "$jobs" --target test_decoder_fuzz
build-asan/tests/cpp/io/test_decoder_fuzz

# The package the Python tests import, built in the CTest build's directory: the libraries
# and apps compiled above are reused (same flags), only the bindings are new. Without build
# isolation, so the CMake that configured `build` (scripts/install_deps.sh) configures it again.
python -m pip install -q --no-build-isolation -C build-dir=build ".[test]"
# Two workers, each taking whole files (fixed ports and clusters stay within one module):
# the end-to-end tests spend most of their time waiting on real-time processes.
python -m pytest -q -n 2 --dist loadfile tests/python
