#!/usr/bin/env bash
# Bad inputs: every cases/*.yaml is a case that pdshell must refuse with a clear message. Usage:
#   tests/bad_inputs/run.sh PDSHELL_BINARY [NAME_PATTERN]
# (NAME_PATTERN, a shell glob such as 'range_*', runs only the matching cases.)
#
# A case file starts with header comment lines (the leading block of '#' lines; other comment
# lines there are free text):
#   # expect-rc: 2            the exit status (required; 2 = a user error)
#   # expect: FRAGMENT        must appear in stderr (one or more lines; all must appear)
#   # reject: FRAGMENT        must not appear in stderr (optional, one or more)
#   # cmd: check | run        the subcommand (default run; a run writes into a fresh DIR/out)
#   # args: ARG ARG ...       extra arguments, split on spaces only (no shell evaluation);
#                             @TMP@ stands for the case's temporary folder, @OUT@ for its
#                             output folder; an -o in args replaces the default output folder
#   # copy: PATH              a file of the repository (relative to its root) copied into the
#                             case's temporary folder before the run (meshes)
#   # setup: HOOK             one of the hooks below, run in the case's temporary folder
#   # case-file: NAME         run on this file of the temporary folder instead of the case
#   # timeout: SECONDS        default 20
#   # pending-fix: yes        a case the code does not handle yet (treated like any other)
#   # note: TEXT              free text
# Each case runs in its own temporary folder TMP, on a copy TMP/NAME.yaml of its file (meshes
# and other files it names are looked up there; data/ holds the malformed meshes cases copy).
# Every refused `run` must leave no points.csv, summary.json or result.vtu in its output
# folder. Each case prints `ok NAME` or `FAIL NAME: why` (BAD_INPUTS_VERBOSE=1 adds each
# case's rc, time and stderr); the last line is `N passed, M failed`, and the exit status is 1
# if any failed.
#
# Every case runs under `ulimit -v` (BAD_INPUTS_VMEM_KB, default 6000000 KB; 0 = no limit; none
# for an AddressSanitizer build) so that a case the code fails to refuse cannot take the machine.
set -u
if [ $# -lt 1 ]; then echo "usage: $0 PDSHELL_BINARY [NAME_PATTERN]" >&2; exit 2; fi
exe="$1"
pattern="${2:-*}"
case "$exe" in /*) ;; *) exe="$PWD/$exe" ;; esac
if [ ! -x "$exe" ]; then echo "FAIL: $exe is not an executable"; echo "0 passed, 1 failed"; exit 1; fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
vmem="${BAD_INPUTS_VMEM_KB:-6000000}"
# AddressSanitizer reserves terabytes of address space: no ulimit -v for such a build.
if [ -z "${BAD_INPUTS_VMEM_KB:-}" ] && grep -qa __asan_init "$exe"; then vmem=0; fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1
if [ "$vmem" != 0 ]; then ulimit -v "$vmem"; fi  # for this shell and all it starts

# A run of the case itself (an explicit one with solver.checkpoint_every) whose checkpoint the
# hooks below take: $1 = the case copy, $2 = output folder, $3... = extra --set assignments.
make_checkpoint() {
  local case_file="$1" dir="$2"; shift 2
  local sets=()
  if [ $# -gt 0 ]; then sets=(--set "$@"); fi
  if ! timeout 20 "$exe" run "$case_file" -o "$dir" ${sets[@]+"${sets[@]}"} > "$dir.log" 2>&1; then
    echo "the run that makes the checkpoint failed: $(tail -c 300 "$dir.log" | tr '\n' ' ')"
    return 1
  fi
  if [ ! -s "$dir/checkpoint.bin" ]; then echo "the run wrote no checkpoint.bin"; return 1; fi
}

# Writes $2 bytes of deterministic binary junk (NULs, high bytes, no newline at the end) to $1.
junk() {
  local n="$2"
  { printf '\177ELF\002\001\001\000\000\000\377\376\375\000\001\002'
    head -c "$n" /dev/zero | tr '\000' '\376'; } > "$1"
}

# Setup hooks: $1 = the case's temporary folder, $2 = its case copy. They print why on failure.
run_setup() {
  local d="$1" cf="$2"
  case "$3" in
    out_parent_file) printf 'a regular file\n' > "$d/afile" ;;
    out_is_file) printf 'a regular file\n' > "$d/outfile" ;;
    case_dir) mkdir "$d/dir.yaml" ;;
    case_empty) : > "$d/empty.yaml" ;;
    case_binary) junk "$d/binary.yaml" 3000 ;;
    mesh_dir) mkdir "$d/mesh.msh" ;;
    mesh_empty) : > "$d/mesh.msh" ;;
    mesh_binary) junk "$d/mesh.msh" 3000 ;;
    restart_dir) mkdir "$d/ck.bin" ;;
    restart_empty) : > "$d/ck.bin" ;;
    restart_garbage) junk "$d/ck.bin" 16000 ;;
    checkpoint_truncated | checkpoint_flipped | checkpoint_other_nx | checkpoint_other_E | \
    checkpoint_magic_garbage | checkpoint_trailing)
      local extra=()
      case "$3" in
        checkpoint_other_nx) extra=(shell.geometry.nx=8 shell.geometry.ny=8) ;;
        checkpoint_other_E) extra=(material.E=100.0e9) ;;
      esac
      make_checkpoint "$cf" "$d/ck_run" ${extra[@]+"${extra[@]}"} || return 1
      local ck="$d/ck_run/checkpoint.bin" size
      size=$(stat -c %s "$ck")
      case "$3" in
        checkpoint_truncated) head -c $((size / 2)) "$ck" > "$d/ck.bin" ;;
        checkpoint_flipped)  # one byte in the middle, inverted
          cp "$ck" "$d/ck.bin"
          local off=$((size / 2)) byte
          byte=$(od -An -tu1 -j "$off" -N1 "$ck" | tr -d ' ')
          # shellcheck disable=SC2059
          printf "$(printf '\\%03o' $((byte ^ 255)))" |
            dd of="$d/ck.bin" bs=1 seek="$off" conv=notrunc status=none || return 1
          cmp -s "$ck" "$d/ck.bin" && { echo "the byte flip changed nothing"; return 1; }
          ;;
        checkpoint_magic_garbage)  # the right magic, then junk of the right size
          head -c 8 "$ck" > "$d/ck.bin"
          head -c $((size - 8)) /dev/zero | tr '\000' '\177' >> "$d/ck.bin" ;;
        checkpoint_trailing) { cat "$ck"; printf 'trailing junk'; } > "$d/ck.bin" ;;
        *) cp "$ck" "$d/ck.bin" ;;
      esac
      rm -rf "$d/ck_run" "$d/ck_run.log" ;;
    *) echo "unknown setup hook '$3'"; return 1 ;;
  esac
}

pass=0
fail=0
failed_names=()
report_fail() { echo "FAIL $1: $2"; fail=$((fail + 1)); failed_names+=("$1"); }
oneline() { tail -c 600 "$1" | tr '\n' '|' | sed 's/|$//; s/|/ | /g'; }

shopt -s nullglob
for spec in "$here"/cases/*.yaml; do
  name="${spec##*/}"
  name="${name%.yaml}"
  # shellcheck disable=SC2053
  [[ $name == $pattern ]] || continue
  d="$tmp/$name"
  mkdir -p "$d"
  cf="$d/$name.yaml"
  cp "$spec" "$cf"
  expect_rc="" cmd=run timeout_s=20 case_file="$cf" bad_header=""
  expects=() rejects=() args=() copies=() setups=()
  while IFS= read -r line; do
    case "$line" in '#'*) ;; *) break ;; esac
    if [[ $line =~ ^#\ ([a-z-]+):\ ?(.*)$ ]]; then
      key="${BASH_REMATCH[1]}" val="${BASH_REMATCH[2]}"
      case "$key" in
        expect-rc) expect_rc="$val" ;;
        expect) expects+=("$val") ;;
        reject) rejects+=("$val") ;;
        cmd) cmd="$val" ;;
        args) read -r -a words <<< "$val"; args+=(${words[@]+"${words[@]}"}) ;;
        copy) copies+=("$val") ;;
        setup) setups+=("$val") ;;
        case-file) case_file="$d/$val" ;;
        timeout) timeout_s="$val" ;;
        pending-fix | note) ;;
        *) bad_header="unknown header key '$key'" ;;
      esac
    fi
  done < "$spec"
  if [ -n "$bad_header" ]; then report_fail "$name" "$bad_header"; continue; fi
  if ! [[ $expect_rc =~ ^[0-9]+$ ]]; then report_fail "$name" "no '# expect-rc: N' header"; continue; fi
  if [ ${#expects[@]} -eq 0 ]; then report_fail "$name" "no '# expect: FRAGMENT' header"; continue; fi
  if [ "$cmd" != run ] && [ "$cmd" != check ]; then report_fail "$name" "cmd '$cmd' is neither run nor check"; continue; fi
  if ! [[ $timeout_s =~ ^[0-9]+$ ]]; then report_fail "$name" "timeout '$timeout_s' is not a number"; continue; fi
  setup_error=""
  for c in ${copies[@]+"${copies[@]}"}; do
    case "$c" in /* | *..*) setup_error="copy '$c': not a path inside the repository"; break ;; esac
    cp "$root/$c" "$d/" 2>/dev/null || { setup_error="copy '$c': cannot copy $root/$c"; break; }
  done
  if [ -z "$setup_error" ]; then
    for s in ${setups[@]+"${setups[@]}"}; do
      if ! why=$(run_setup "$d" "$cf" "$s" 2>&1); then setup_error="setup $s: $why"; break; fi
    done
  fi
  if [ -n "$setup_error" ]; then report_fail "$name" "$setup_error"; continue; fi

  out="$d/out"
  full=()
  has_o=0
  prev=""
  for a in ${args[@]+"${args[@]}"}; do
    a="${a//@TMP@/$d}"
    a="${a//@OUT@/$out}"
    if [ "$prev" = -o ] || [ "$prev" = --output ]; then out="$a"; has_o=1; fi
    full+=("$a")
    prev="$a"
  done
  if [ "$cmd" = run ] && [ $has_o -eq 0 ]; then full+=(-o "$out"); fi
  start=${EPOCHREALTIME/[.,]/}
  rc=0
  for attempt in 1 2 3 4 5; do
    # (the outer braces keep bash's own "Segmentation fault" notice out of the report)
    { timeout -k 5 "$timeout_s" "$exe" "$cmd" "$case_file" ${full[@]+"${full[@]}"} \
        > "$d/stdout" 2> "$d/stderr"; } 2> /dev/null
    rc=$?
    # 126/127: the binary is being relinked right now (a concurrent build): wait for it.
    if [ $rc -ne 126 ] && [ $rc -ne 127 ] || [ $attempt -eq 5 ]; then break; fi
    sleep 2
  done
  err=$(< "$d/stderr")
  ms=$(( (${EPOCHREALTIME/[.,]/} - start) / 1000 ))
  why=""
  if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
    why="timed out after ${timeout_s} s (rc $rc)"
  elif [ "$rc" != "$expect_rc" ]; then
    why="rc $rc, expected $expect_rc"
  fi
  for f in ${expects[@]+"${expects[@]}"}; do
    [[ $err == *"$f"* ]] || why="${why:+$why; }stderr lacks '$f'"
  done
  for f in ${rejects[@]+"${rejects[@]}"}; do
    if [[ $err == *"$f"* ]]; then why="${why:+$why; }stderr has '$f'"; fi
  done
  if [ "$expect_rc" != 0 ] && [[ $err == *"internal error"* ]]; then
    why="${why:+$why; }stderr says 'internal error'"
  fi
  if [ "$cmd" = run ] && [ "$expect_rc" != 0 ]; then
    for r in points.csv summary.json result.vtu; do
      if [ -e "$out/$r" ]; then why="${why:+$why; }the failed run wrote $r"; fi
    done
  fi
  if [ -n "$why" ]; then
    report_fail "$name" "$why; stderr: $(oneline "$d/stderr")"
  else
    echo "ok $name"
    pass=$((pass + 1))
  fi
  [ "${BAD_INPUTS_VERBOSE:-0}" = 1 ] && echo "   [$name: rc $rc, ${ms} ms] $(oneline "$d/stderr")"
  rm -rf "$d"
done
if [ $((pass + fail)) -eq 0 ]; then echo "FAIL: no case matches '$pattern'"; fail=1; fi
if [ ${#failed_names[@]} -gt 0 ]; then echo "failed: ${failed_names[*]}"; fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
