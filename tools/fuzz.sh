#!/usr/bin/env bash
# tools/fuzz.sh [SECONDS [TARGET...]]: build the libFuzzer targets (fuzz/: clang++ with
# -fsanitize=fuzzer,address,undefined) into build-fuzz/, installing clang if missing, then run each
# target (default: fuzz_case and fuzz_gmsh) for SECONDS (default 60) from its seed corpus.
#
# Nothing is written into the repository: each target runs in a temporary working folder with its
# corpus copied into a temporary folder (the case fuzzer's working folder holds copies of the
# tests/data meshes, which the seeds in fuzz/seeds/case name). A crashing input (crash-*, leak-*,
# timeout-*, oom-*) is kept under build-fuzz/crashes/<target>/ and the fuzzer's log under
# build-fuzz/logs/<target>.log; reproduce with `build-fuzz/fuzz/<target> <input>` run from an
# empty folder. Exits non-zero if any target crashed.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
secs="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_case fuzz_gmsh)
case "$secs" in '' | *[!0-9]*) echo "usage: tools/fuzz.sh [SECONDS [TARGET...]]" >&2; exit 2 ;; esac

bash "$here/tools/ensure_deps.sh" fuzz
bdir="$here/build-fuzz"
jobs=$(nproc 2>/dev/null || echo 2)
mkdir -p "$bdir/logs"
t0=$(date +%s)
# -O1 -g without NDEBUG: asserts stay on, frames stay readable.
cmake -S "$here" -B "$bdir" -DCMAKE_CXX_COMPILER="${PDSHELL_FUZZ_CXX:-clang++}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DPDSHELL_ENABLE_FUZZ=ON -DPDSHELL_ENABLE_TESTS=OFF -DPDSHELL_ENABLE_BENCH=OFF \
  -DPDSHELL_ENABLE_MPI=OFF >"$bdir/logs/configure.log" 2>&1 ||
  { cat "$bdir/logs/configure.log" >&2; echo "fuzz: configure failed" >&2; exit 1; }
if ! cmake --build "$bdir" -j "$jobs" --target "${targets[@]}" >"$bdir/logs/build.log" 2>&1; then
  grep -E "error|Error" "$bdir/logs/build.log" | head -40 >&2 || true
  echo "fuzz: build failed (log: $bdir/logs/build.log)" >&2
  exit 1
fi
echo "fuzz: build of ${targets[*]} took $(( $(date +%s) - t0 )) s"

tmp="$(mktemp -d "${TMPDIR:-/tmp}/pdshell-fuzz.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export OMP_NUM_THREADS=1

summary=() failed=0
for t in "${targets[@]}"; do
  exe="$bdir/fuzz/$t"
  corpus="$tmp/$t/corpus" work="$tmp/$t/work" art="$bdir/crashes/$t"
  mkdir -p "$corpus" "$work" "$tmp/$t/tmp" "$art"
  dict=()
  case "$t" in
    fuzz_case)
      shopt -s nullglob globstar
      seeds=("$here"/examples/**/*.yaml "$here"/tests/data/*.yaml "$here"/fuzz/seeds/case/*.yaml)
      shopt -u nullglob globstar
      cp "$here"/tests/data/*.msh "$work/"
      dict=(-dict="$here/fuzz/case.dict") ;;
    fuzz_gmsh)
      shopt -s nullglob globstar
      seeds=("$here"/tests/data/*.msh "$here"/examples/**/*.msh)
      shopt -u nullglob globstar
      dict=(-dict="$here/fuzz/gmsh.dict") ;;
    *) seeds=() ;;
  esac
  # Seeds by number: two examples may share a file name. A case seed also comes coarsened
  # (grid counts of 10 or more set to 6): the examples' full grids take 0.1-1 s per run here.
  i=0
  for s in ${seeds[@]+"${seeds[@]}"}; do
    i=$((i + 1))
    cp "$s" "$corpus/seed$i-$(basename "$s")"
    if [ "$t" = fuzz_case ]; then
      sed -E 's/\b(nx|ny|n_axial|n_hoop|n_phi|n_t|ns|nt): *[0-9]{2,}/\1: 6/g' "$s" \
        >"$corpus/seed$i-coarse-$(basename "$s")"
    fi
  done
  log="$bdir/logs/$t.log"
  echo "fuzz: $t for $secs s from ${#seeds[@]} seeds (log: $log)"
  start=$(date +%s)
  rc=0
  (cd "$work" && TMPDIR="$tmp/$t/tmp" "$exe" -max_total_time="$secs" -rss_limit_mb=2048 \
     -timeout=10 -print_final_stats=1 -artifact_prefix="$art/" ${dict[@]+"${dict[@]}"} \
     "$corpus" </dev/null >"$log" 2>&1) || rc=$?
  took=$(( $(date +%s) - start ))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  [ -n "$runs" ] || runs=$(grep -oE '^#[0-9]+' "$log" | tail -1 | tr -d '#')
  [ -n "$rate" ] || rate=$(grep -oE 'exec/s: [0-9]+' "$log" | tail -1 | sed 's/exec\/s: //')
  if [ "$rc" -eq 0 ]; then
    summary+=("$t: ${runs:-?} runs in $took s (${rate:-?} exec/s), no crash")
  else
    failed=1
    unit=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -1)
    echo "---- $t: the end of $log ----" >&2
    tail -60 "$log" >&2
    summary+=("$t: ${runs:-?} runs in $took s (${rate:-?} exec/s), CRASH (exit $rc), input: ${unit:-none written, see $log}")
  fi
done
printf '%s\n' "${summary[@]}"
exit "$failed"
