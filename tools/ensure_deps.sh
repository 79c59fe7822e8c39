#!/usr/bin/env bash
# Install the Debian packages pdshell needs, if any are missing (Debian 12, run as root).
# `ensure_deps.sh mpi` adds OpenMPI and PETSc for the distributed build (PDSHELL_ENABLE_MPI=ON,
# ./test).
set -euo pipefail
pkgs=(cmake g++ make pkg-config libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev
      libsuitesparse-dev libmuparser-dev libgtest-dev libgmock-dev libbenchmark-dev
      python3-matplotlib libopenblas0-pthread)
if [ "${1:-}" = "mpi" ]; then pkgs+=(libopenmpi-dev openmpi-bin libpetsc-real-dev); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "pdshell: installing missing Debian packages: ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
