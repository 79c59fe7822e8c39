#include "solver/static_problem.hpp"

#include <cmath>

#include "core/error.hpp"
#include "model/stiffness.hpp"
#include "solver/adr.hpp"
#include "solver/implicit.hpp"

namespace pdshell {

std::vector<double> StaticProblem::initial_state() const {
  std::vector<double> q(n_dofs(), 0.0);
  for (std::int64_t i = 0; i < n_dofs(); ++i)
    if (fixed[i]) q[i] = prescribed[i];
  expand(q.data());
  return q;
}

void StaticProblem::expand(double* q) const {
  expand_ghosts(ghosts(), q);
}

void StaticProblem::internal_residual(double* q, double* r, bool halo_fresh) const {
  if (!halo_fresh) {
    expand(q);
    exchange(q);
  }
  model->internal_forces(q, r);
  for (const auto& g : ghosts())
    g.fold(r + std::int64_t{kDofsPerPoint} * g.point, r + std::int64_t{kDofsPerPoint} * g.partner);
}

void StaticProblem::residual(double* q, double* r, double load_factor) const {
  internal_residual(q, r);
  const std::int64_t n = n_dofs();
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) r[i] = fixed[i] ? 0.0 : r[i] + load_factor * f_ext[i];
}

double StaticProblem::norm_free(const double* r) const {
  double s = 0.0;
  const std::int64_t n = n_owned_dofs();
#pragma omp parallel for schedule(static) reduction(+ : s)
  for (std::int64_t i = 0; i < n; ++i)
    if (!fixed[i]) s += r[i] * r[i];
  return std::sqrt(sum(s));
}

void StaticProblem::ordered_sums(const std::vector<double>& terms, int k, double* out) const {
  if (partition) return partition->ordered_sums(terms, k, out);
  for (int s = 0; s < k; ++s) out[s] = 0.0;
  for (std::size_t i = 0; i < terms.size(); ++i) out[i % k] += terms[i];
}

double StaticProblem::strain_energy(double* q) const {
  if (!partition) return model->strain_energy(q);
  exchange(q);
  const std::vector<double> W = model->energy_density(q);
  const auto& cl = model->cloud();
  double U = 0.0;
  for (Index k = 0; k < partition->n_owned_owners; ++k) U += cl.owner_area[k] * W[k];
  return sum(U);
}

std::vector<double> StaticProblem::row_abs_sums() const {
  std::vector<double> S = stiffness_row_abs_sums(*model);
  if (partition) partition->fold_points(S.data(), kDofsPerPoint);
  for (const auto& g : ghosts())  // Σ_c |T[c][d]| S_c: a bound of (Tᵀ K T)'s rows
    for (int d = 0; d < kDofsPerPoint; ++d)
      for (int c = 0; c < kDofsPerPoint; ++c)
        S[kDofsPerPoint * g.partner + d] += std::abs(g.T(c, d)) * S[kDofsPerPoint * g.point + c];
  return S;
}

double history_factor(const std::vector<std::pair<double, double>>& h, double t) {
  if (h.empty()) return 1.0;
  if (t <= h.front().first) return h.front().second;
  for (std::size_t i = 1; i < h.size(); ++i)
    if (t <= h[i].first) {
      const double a = (t - h[i - 1].first) / (h[i].first - h[i - 1].first);
      return (1 - a) * h[i - 1].second + a * h[i].second;
    }
  return h.back().second;
}

SolveResult solve_static(const StaticProblem& problem, const SolverSettings& settings,
                         const ProgressFn& progress) {
  if (settings.type == SolverKind::adr) return solve_adr(problem, settings, progress);
  if (settings.type == SolverKind::implicit) return solve_implicit(problem, settings, progress);
  throw Error("solver.type", std::string("'") + solver_name(settings.type) +
                                 "' is not a static solver (known: implicit, adr)");
}

}  // namespace pdshell
