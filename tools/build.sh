#!/usr/bin/env bash
# Configure and build pdshell (Release) into build/; arguments go to cmake.
# With -DPDSHELL_ENABLE_MPI=ON it also builds build/app/pdshell_mpi (and installs OpenMPI).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mpi=""
case " $* " in *" -DPDSHELL_ENABLE_MPI=ON "*) mpi=mpi ;; esac
bash "$here/tools/ensure_deps.sh" $mpi
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$here/build" -j "$jobs" 2>&1 | grep -E "error|warning|Error" || true
test -x "$here/build/app/pdshell" || { echo "pdshell: build failed (run: cmake --build build)" >&2; exit 1; }
