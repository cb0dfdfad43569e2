#!/usr/bin/env bash
# Install what building and testing softgrip needs on a fresh Debian machine (run as root,
# or with sudo available): GoogleTest and CAN tools from Debian, build and test tools from PyPI
# (OpenCV, headless, for softgrip track and its tests).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"

apt_packages=(libgtest-dev libgmock-dev libbenchmark-dev libtomlplusplus-dev iproute2 can-utils)
# The board firmware (firmware/, docs/firmware.md): its cross toolchain, newlib and the emulator
# its tests run it in; without recommends (~113 MB to download, ~0.9 GB installed).
firmware_packages=(make gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm)
missing=() missing_firmware=()
for p in "${apt_packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
for p in "${firmware_packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing_firmware+=("$p"); done
if [ "$((${#missing[@]} + ${#missing_firmware[@]}))" -gt 0 ]; then
  $SUDO apt-get update -qq
fi
if [ "${#missing[@]}" -gt 0 ]; then
  $SUDO apt-get install -y -qq "${missing[@]}"
fi
if [ "${#missing_firmware[@]}" -gt 0 ]; then
  $SUDO apt-get install -y -qq --no-install-recommends "${missing_firmware[@]}"
fi

python -m pip install -q "scikit-build-core>=0.9" "pybind11>=2.12" "cmeel-eigen>=3.4" cmake ninja \
  numpy scipy matplotlib pytest pytest-xdist hypothesis sympy cantools tqdm \
  "opencv-python-headless>=4.8" "dask[distributed]>=2023.1" "pyarrow>=12" "optuna>=3.0" \
  "mcap>=1.1" "pandas>=1.5" "jsonschema>=4.0"
