#!/usr/bin/env bash
# Installs what liqcrit needs from Debian packages (only what is missing), then configures and
# builds one CMake preset. Usage: scripts/setup.sh [release|asan]   (run as root, or with sudo)
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}

packages=(build-essential cmake pkg-config libeigen3-dev libhdf5-dev libnetcdf-dev
  libnetcdf-c++4-dev netcdf-bin hdf5-tools libfftw3-dev libboost-program-options-dev
  libboost-graph-dev libgtest-dev libbenchmark-dev python3 python3-numpy python3-netcdf4
  python3-h5py python3-xarray liblemon-dev python3-skimage lammps)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [[ $(id -u) -eq 0 ]] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$jobs"
