# Sourced by the MPI test scripts: a scratch folder $tmp (removed on exit) and fail=0, one
# OpenMP thread per process, mpirun as root,
# `run NP ARGS...` = `$mpiexec -np NP --oversubscribe $exe run ARGS...`, and the comparisons.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Idle processes yield the core (CI machines have 2 cores shared with other tests).
export OMPI_MCA_mpi_yield_when_idle=1
# Containers often forbid the cross-process memory copy OpenMPI's shared-memory transport tries.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
run() { local np=$1; shift; "$mpiexec" -np "$np" --oversubscribe "$exe" run "$@"; }
mpi_tests_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# compare A.csv B.csv TOL_U TOL_R [TOL_DAMAGE]: tests/compare_points.py.
compare() { python3 "$mpi_tests_dir/compare_points.py" "$@"; }
# summary_field SUMMARY.json KEY: one value of a run's summary.
summary_field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
