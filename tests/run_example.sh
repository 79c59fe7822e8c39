#!/usr/bin/env bash
# An example at the ctest resolution: run_example.sh PDSHELL CASE OUTDIR NAME [SETTINGS...] runs
# `PDSHELL run CASE -o OUTDIR --set SETTINGS...`, then checks its results
# (tests/check_example.py NAME OUTDIR).
set -u
exe="$1" case_file="$2" out="$3" name="$4"
shift 4
"$exe" run "$case_file" -o "$out" --set "$@" || exit 1
exec /usr/bin/python3 "$(dirname "$0")/check_example.py" "$name" "$out"
