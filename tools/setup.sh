#!/usr/bin/env bash
# Installs what demcrete needs from Debian's packages, when missing (run as root,
# or with sudo available). Idempotent and quiet when everything is there.
set -euo pipefail
packages=(
  cmake g++ make              # build
  libeigen3-dev               # small fixed-size vectors (Vec3) in the engine
  libtomlplusplus-dev         # scenario files (TOML), with line numbers for errors
  libcli11-dev                # the command line
  libfmt-dev                  # formatting of reports and file names
  nlohmann-json3-dev          # summary.json and JSON output
  libgtest-dev                # the test suite (GoogleTest)
  libbenchmark-dev            # micro-benchmarks (Google Benchmark)
  python3-vtk9                # tests read the VTK output with a real VTK reader
  python3-matplotlib python3-numpy  # PNG plots
  libhdf5-dev                 # checkpoints (HDF5)
  zlib1g-dev                  # the VTK snapshots' compression
  python3-h5py                # tests read the checkpoints with a real HDF5 reader
  clang libclang-rt-dev       # the libFuzzer harnesses of the readers (tools/fuzz.sh)
  pybind11-dev python3-pybind11 python3-dev  # the Python module demcrete (python/, docs/python.md)
  python3-pytest              # its tests (python/tests/)
  libopenmpi-dev openmpi-bin  # one run on several MPI ranks (docs/parallel.md)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
