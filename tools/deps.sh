#!/usr/bin/env bash
# Installs the Debian packages pinpoint needs, and only those that are missing,
# so that a second run costs one dpkg query. Usage: tools/deps.sh [build|test]
set -euo pipefail
group=${1:-build}
build_pkgs=(g++ cmake ninja-build pkg-config libeigen3-dev libembree-dev libopencv-dev
  libgdal-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libtomlplusplus-dev
  nlohmann-json3-dev python3-matplotlib libglpk-dev
  libopenmpi-dev openmpi-bin)  # MPI: mpirun -np N pinpoint eval|train (optional to the build)
# Cross targets of the flight module (with the C++ library of the bare-metal target)
# and the emulators that run them.
test_pkgs=(g++-aarch64-linux-gnu g++-powerpc-linux-gnu g++-sparc64-linux-gnu g++-12-multilib-sparc64-linux-gnu
  gcc-arm-none-eabi libnewlib-arm-none-eabi
  libstdc++-arm-none-eabi-newlib qemu-user
  qemu-system-arm valgrind clang-format-14
  python3-dev python3-pybind11 python3-numpy python3-pytest  # the Python module (python/) and its pytest suites
  python3-onnx)  # python.onnx: onnx's checker on the exported graph (about 12 MB; python3-torch, large, is not installed)
pkgs=("${build_pkgs[@]}")
if [ "$group" = test ]; then pkgs+=("${test_pkgs[@]}"); fi

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "deps: installing ${missing[*]}" >&2
  sudo_cmd=""
  if [ "$(id -u)" != 0 ]; then sudo_cmd=sudo; fi
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
