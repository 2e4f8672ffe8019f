#!/usr/bin/env bash
# Installs the Debian packages radar_extract needs, only those that are missing.
# Runs apt-get as root directly, or through sudo for a normal user.
set -euo pipefail

packages=(
  cmake ninja-build g++ clang clang-format libclang-rt-14-dev git
  libeigen3-dev libxsimd-dev libceres-dev libpng-dev
  doctest-dev libfmt-dev libcli11-dev nlohmann-json3-dev libnanoflann-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  libopencv-dev  # tests only: the oracle for the authors' OpenCV numerics (tests/oracle)
  chromium  # tests only: report.html in headless Chromium (tests/study)
  slurm-wlm munge  # tests only: the local Slurm cluster of ctest slurm (tests/slurm)
  valgrind  # benchmarks: instructions per scan under callgrind (scripts/run-benchmarks.sh)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
echo "install-deps: installing ${missing[*]}"
"${as_root[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq "${missing[@]}"
