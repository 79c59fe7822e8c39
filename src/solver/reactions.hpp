// Support reactions: the forces and moments the supports exert on the structure, per support
// (docs/model.md §13).
//
// For a fixed DOF i (fixed layers, clamped groups, constraints): R_i = −(f_int,i + f_ext,i), the
// residual it would carry if it were free (f_int with the mirrored layers' forces folded on).
// For a mirrored layer point g with partner p (q_g = T q_p, Ghost): the tie holds g against the
// force f_g the structure exerts on it (−f_g at g) and passes Tᵀ f_g to p, so the support's share
// is −f_g at x_g and Tᵀ f_g at x_p. Since the internal forces sum to zero (the energy is invariant
// under a translation), Σ R + Σ f_ext = 0 exactly in force; in moment to the accuracy of the
// energy's invariance under a rigid rotation (exact on a flat shell up to the non-variational
// drilling term). Dynamic runs: the same static form (no inertia of the fixed DOFs: they do not
// accelerate when held at zero).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "solver/static_problem.hpp"

namespace pdshell {

// One per entry of problem.support_names (a fixed DOF's reaction goes to its support_of group),
// plus "other" when some fixed DOF (or mirrored layer) lies outside every group; the same on every
// process of a distributed run (a collective call). q: expanded, halo fresh (as after
// residual()). `load_factor` scales f_ext as in residual().
std::vector<Reaction> compute_reactions(const StaticProblem& problem, const double* q,
                                        double load_factor = 1.0);
// The same from the model's internal forces f = f_int(q) (ShellModel::internal_forces, ghosts
// not folded), where the caller has them already.
std::vector<Reaction> reactions_from_forces(const StaticProblem& problem,
                                            const std::vector<double>& f, double load_factor = 1.0);

// Σ of the applied nodal forces and moments (about the origin) times load_factor, as a Reaction
// named "applied" (collective).
Reaction applied_loads(const StaticProblem& problem, double load_factor = 1.0);

}  // namespace pdshell
