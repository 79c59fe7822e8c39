#!/usr/bin/env bash
# Kernel performance table (docs/performance.md): STREAM bandwidth, force-kernel bond
# evaluations per second on a plate and a cylindrical panel (1 and 2 threads), bytes and memory
# per bond, optionally LAMMPS peri/lps side by side; with --all every row of the speed issue's
# table (explicit, static, time to accuracy, quasi-static, processes: tools/bench.py).
#   tools/bench.sh [--lammps] [--all [--million]] [--min-time S]
#   PDSHELL_BENCH_N=300 PDSHELL_BENCH_STATIC="40 60 80" tools/bench.sh --all  (quick)
# Build first (tools/build.sh). --lammps installs Debian's lammps package if it is missing.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
for b in pdshell_bench pdshell_stream; do
  test -x "$here/build/bench/$b" || { echo "bench: build/bench/$b missing (run tools/build.sh; needs libbenchmark-dev)" >&2; exit 1; }
done
# Debian's python3 (numpy, for --all's accuracy row); the python3 first on PATH may lack it.
py=/usr/bin/python3
[ -x "$py" ] || py=python3
exec "$py" "$here/tools/bench.py" "$@"
