// The implicit static solver: flexible GMRES on the force kernel, preconditioned by a sparse
// Cholesky factorisation of the sparsified bond stiffness (docs/performance.md).
#pragma once
#include <memory>
#include <vector>

#include "solver/static_problem.hpp"

namespace pdshell {

// Keeps the implicit solver's factorised preconditioner between solves of the same structure
// (same fixed DOFs) whose bonds change little — the rounds and steps of a quasi-static run.
// A kept factorisation of the intact stiffness still preconditions the cracked one well; it is
// renewed when GMRES needs more than three times the iterations it took when fresh.
class ImplicitWorkspace {
 public:
  ImplicitWorkspace();
  ~ImplicitWorkspace();
  ImplicitWorkspace(const ImplicitWorkspace&) = delete;
  ImplicitWorkspace& operator=(const ImplicitWorkspace&) = delete;
  struct Impl;
  std::unique_ptr<Impl> impl;
  int factorisations = 0;  // how many times the preconditioner was (re)built
};

// `guess` (optional, size n_dofs): starting state for the free DOFs (warm start); the relative
// residual is still measured against the residual of the cold start.
SolveResult solve_implicit(const StaticProblem& problem, const SolverSettings& settings,
                           const ProgressFn& progress, ImplicitWorkspace* workspace = nullptr,
                           const std::vector<double>* guess = nullptr);

}  // namespace pdshell
