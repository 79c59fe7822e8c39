#!/usr/bin/env bash
# Install the Debian packages pdshell needs, if any are missing (Debian 12, run as root).
# python3-meshio is for tools/convert_mesh.py (Abaqus / Exodus meshes to MSH 4.1).
# `ensure_deps.sh mpi` adds OpenMPI and PETSc for the distributed build (PDSHELL_ENABLE_MPI=ON,
# ./test). `ensure_deps.sh fuzz` adds clang 14 with its sanitizer and libFuzzer runtimes and its
# OpenMP (libomp) for the fuzz targets (tools/fuzz.sh); these must install.
set -euo pipefail
pkgs=(cmake g++ make pkg-config libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev
      libsuitesparse-dev libmuparser-dev zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev
      python3-matplotlib python3-meshio libopenblas0-pthread)
extra=()
if [ "${1:-}" = "mpi" ]; then extra=(libopenmpi-dev openmpi-bin libpetsc-real-dev); fi
if [ "${1:-}" = "fuzz" ]; then pkgs+=(clang libclang-rt-14-dev libomp-14-dev); fi
missing=() missing_extra=()
for p in "${pkgs[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
for p in "${extra[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing_extra+=("$p")
done
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
if [ ${#missing[@]} -gt 0 ] || [ ${#missing_extra[@]} -gt 0 ]; then $SUDO apt-get update -qq; fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "pdshell: installing missing Debian packages: ${missing[*]}" >&2
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
# The distributed build's packages are not needed by pdshell itself: if they cannot be
# installed, say so and go on (tools/build.sh then builds without MPI).
if [ ${#missing_extra[@]} -gt 0 ]; then
  echo "pdshell: installing missing Debian packages: ${missing_extra[*]}" >&2
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing_extra[@]}" >/dev/null ||
    echo "pdshell: WARNING: could not install ${missing_extra[*]}; the MPI build is skipped" >&2
fi
