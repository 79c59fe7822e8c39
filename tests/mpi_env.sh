# Sourced by the MPI test scripts: one OpenMP thread per process, mpirun as root, and
# `run NP ARGS...` = `$mpiexec -np NP --oversubscribe $exe run ARGS...`.
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Idle processes yield the core (CI machines have 2 cores shared with other tests).
export OMPI_MCA_mpi_yield_when_idle=1
# Containers often forbid the cross-process memory copy OpenMPI's shared-memory transport tries.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
run() { local np=$1; shift; "$mpiexec" -np "$np" --oversubscribe "$exe" run "$@"; }
