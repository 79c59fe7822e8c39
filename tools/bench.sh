#!/usr/bin/env bash
# Kernel performance table (docs/performance.md): STREAM bandwidth, force-kernel bond
# evaluations per second on a plate and a cylindrical panel (1 and 2 threads), bytes and memory
# per bond, optionally LAMMPS peri/lps side by side.
#   tools/bench.sh [--lammps] [--min-time S]        PDSHELL_BENCH_N=300 tools/bench.sh  (quick)
# Build first (tools/build.sh). --lammps installs Debian's lammps package if it is missing.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
for b in pdshell_bench pdshell_stream; do
  test -x "$here/build/bench/$b" || { echo "bench: build/bench/$b missing (run tools/build.sh; needs libbenchmark-dev)" >&2; exit 1; }
done
exec python3 "$here/tools/bench.py" "$@"
