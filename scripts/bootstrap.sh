#!/usr/bin/env bash
# Installs what hysim needs on Debian 12, only the packages that are missing. Run as root.
set -euo pipefail

packages=(
  build-essential cmake ninja-build git pkg-config  # toolchain
  libeigen3-dev libsundials-dev libboost-graph-dev libfmt-dev
  libsdp-dev liblapack-dev libblas-dev      # CSDP and the BLAS/LAPACK it links
  catch2 libcli11-dev nlohmann-json3-dev libbenchmark-dev
  gnuplot-nox                               # plots of the reproduction
  python3                                   # the reproduction's closed-form checks
  python3-dev pybind11-dev                  # the Python package hysim (python/)
  python3-numpy python3-matplotlib python3-pytest  # its arrays, plots and tests
  doxygen graphviz                          # the API reference (docs target, ctest docs_reference)
  libcsv-dev                                # experiment logs (RFC 4180 CSV)
  libopenmpi-dev openmpi-bin                # sweeps over MPI ranks
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "hysim: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}"
else
  echo "hysim: all build dependencies are installed"
fi
