// The implicit static solve of a distributed run through PETSc (docs/cluster.md "Implicit solves
// on several processes"). Built only into pdshell_mpi, and only when PETSc was found
// (PDSHELL_HAVE_PETSC); without it implicit runs on several processes are refused.
//
// Unknowns: the free owned DOFs of every process, numbered contiguously per process in rank order.
// Operator: a PETSc shell matrix whose product is the linear force kernel,
// K v = −(f_int(v) − f_int(0)) (v zero on fixed DOFs; = −(r(q0 + v) − r(q0)), the kernel being
// affine) through StaticProblem::residual (it refreshes the halo), so the equations are exactly
// the serial implicit solver's (same unsymmetric drilling rows, same dilatation coupling).
// Right-hand side: r(q0), q0 = the prescribed values.
// Preconditioner matrix: the sparsified, symmetric-drilling bond stiffness
// (model/stiffness.hpp, keep radius solver.preconditioner_radius) of the owned free rows, with
// their couplings to other processes' DOFs, as a symmetric PETSc MPIAIJ matrix.
// Default method: GMRES(solver.gmres_restart), right preconditioned (the tolerance is on the true
// residual ||b − K x|| / ||b||, as in the serial solver); preconditioner: restricted additive
// Schwarz (PCASM) with one subdomain per process, overlap 3 (a process's rows plus three layers
// of the matrix graph around them: about a horizon of points), each subdomain matrix factorised
// by CHOLMOD (Cholesky). On one process that is the serial solver's preconditioner. (Block
// Jacobi, overlap 0, needs 3.5x the iterations on 2 processes: docs/cluster.md.)
// PETSc options (the PETSC_OPTIONS environment variable, or solver.petsc_options) override any of
// it, e.g. "-pc_asm_overlap 2", "-pc_type gamg" or "-ksp_type fgmres -ksp_monitor".
#pragma once
#include "solver/static_problem.hpp"

namespace pdshell {

// Starts PETSc (on MPI_COMM_WORLD, already started by MpiSession) for the object's lifetime.
class PetscSession {
 public:
  PetscSession();
  ~PetscSession();
  PetscSession(const PetscSession&) = delete;
  PetscSession& operator=(const PetscSession&) = delete;
};

// Solves problem (distributed or not) for q; settings as for solve_implicit. `petsc_options`
// (e.g. "-pc_type gamg") are added to PETSc's options for this solve. Throws Error
// ("solver.max_iterations") when GMRES does not reach the tolerance.
SolveResult solve_implicit_petsc(const StaticProblem& problem, const SolverSettings& settings,
                                 const ProgressFn& progress);

}  // namespace pdshell
