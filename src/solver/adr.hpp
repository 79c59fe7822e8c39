// Adaptive dynamic relaxation (docs/model.md §9): the static solve and the seed's stepper.
#pragma once
#include <vector>

#include "solver/static_problem.hpp"

namespace pdshell {

SolveResult solve_adr(const StaticProblem& problem, const SolverSettings& settings,
                      const ProgressFn& progress);

// ADR's stable fictitious masses λ_ii = ¼ Σ_j |K_ij| (Δt = 1) of the problem's structure.
std::vector<double> adr_masses(const StaticProblem& problem);

// The seed's quasi-static scheme (§7.4): the ADR state (q, v) carries over from one load step to
// the next and each step runs a fixed number of ADR iterations, so the state trails equilibrium
// and a crack advances at a rate set by the ADR pseudo-time. Masses from the intact structure.
class AdrStepper {
 public:
  explicit AdrStepper(const StaticProblem& problem);
  // Sets the prescribed DOFs of `pb` (this step's loads), then runs `iterations` iterations.
  void advance(const StaticProblem& pb, int iterations);
  std::vector<double> q, v;
  double residual = 0.0;  // ||r|| over free DOFs after the last iteration [N]

 private:
  std::vector<double> lam_, f_, f_old_;
  bool started_ = false;
};

}  // namespace pdshell
