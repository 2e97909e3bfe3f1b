#!/usr/bin/env bash
# Installs what liqcrit needs from Debian packages (only what is missing), then configures and
# builds one CMake preset (every target, or only the TARGETs).
# Usage: scripts/setup.sh [release|asan] [TARGET...]   (run as root, or with sudo)
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
targets=("${@:2}")

# Build and test dependencies. Benchmark peers (lammps, python3-skimage) are installed by the
# benchmark scripts that use them, not here.
scripts/install_packages.sh build-essential cmake pkg-config libeigen3-dev libhdf5-dev \
  libnetcdf-dev netcdf-bin hdf5-tools libfftw3-dev \
  libboost-program-options-dev libboost-graph-dev liblemon-dev libgtest-dev libbenchmark-dev \
  python3 python3-dev python3-numpy python3-netcdf4 python3-h5py python3-xarray \
  pybind11-dev python3-pybind11 python3-pytest python3-dask python3-distributed \
  openmpi-bin libopenmpi-dev

jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset "$preset" >/dev/null
if ((${#targets[@]})); then
  cmake --build --preset "$preset" --target "${targets[@]}" -j "$jobs"
else
  cmake --build --preset "$preset" -j "$jobs"
fi
