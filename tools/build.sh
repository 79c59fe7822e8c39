#!/usr/bin/env bash
# Configure and build pdshell (Release) into build/; arguments go to cmake.
# With -DPDSHELL_ENABLE_MPI=ON it also builds build/app/pdshell_mpi (and installs OpenMPI).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mpi=""
case " $* " in *" -DPDSHELL_ENABLE_MPI=ON "*) mpi=mpi ;; esac
bash "$here/tools/ensure_deps.sh" $mpi
args=("$@")
if [ -n "$mpi" ] && ! dpkg -s libopenmpi-dev >/dev/null 2>&1; then
  echo "pdshell: WARNING: OpenMPI is missing: building without MPI (no pdshell_mpi, no MPI tests)" >&2
  args=()
  for a in "$@"; do [ "$a" = "-DPDSHELL_ENABLE_MPI=ON" ] || args+=("$a"); done
  args+=(-DPDSHELL_ENABLE_MPI=OFF)
fi
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release ${args[@]+"${args[@]}"} >/dev/null
# A failed build fails this script (the old binaries would otherwise be run as if current).
log="$here/build/build.log"
if ! cmake --build "$here/build" -j "$jobs" >"$log" 2>&1; then
  grep -E "error|Error" "$log" | head -40 >&2 || true
  echo "pdshell: build failed (full log: $log)" >&2
  exit 1
fi
grep -E "warning" "$log" || true
test -x "$here/build/app/pdshell" || { echo "pdshell: build failed (run: cmake --build build)" >&2; exit 1; }
