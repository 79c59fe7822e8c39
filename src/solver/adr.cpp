// Adaptive dynamic relaxation (docs/model.md §9; seed App. E; Kilic & Madenci 2010).
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "model/stiffness.hpp"
#include "solver/static_problem.hpp"
#include "solver/adr.hpp"

namespace pdshell {

// Stable fictitious masses: λ_ii = ¼ Δt² Σ_j |K_ij| with Δt = 1, one value shared by the three
// translations and one by the three rotations of a point, so the mass is frame invariant.
std::vector<double> adr_masses(const StaticProblem& problem) {
  const ShellModel& model = *problem.model;
  std::vector<double> m = problem.row_abs_sums();  // folded rows: a bound of the rows of Tᵀ K T
  for (Index P = 0; P < model.n_points(); ++P) {
    for (int g = 0; g < 2; ++g) {
      double* mp = &m[kDofsPerPoint * P + 3 * g];
      const double v = 0.25 * std::max({mp[0], mp[1], mp[2], 1e-300});
      mp[0] = mp[1] = mp[2] = v;
    }
  }
  return m;
}

// One ADR iteration in three parts (Kilic & Madenci 2010), shared by solve_adr and AdrStepper.
// v^{1/2} = Δt F^0 / (2 λ):
static void adr_start(const StaticProblem& pb, const std::vector<double>& lam,
                      const std::vector<double>& f, std::vector<double>& v) {
  // Owned DOFs only (distributed runs): halo entries are copies, refreshed by the residual.
  const std::int64_t n = pb.n_owned_dofs();
  for (std::int64_t i = 0; i < n; ++i) v[i] = pb.fixed[i] ? 0.0 : 0.5 * f[i] / lam[i];
}

// q += v on the free DOFs (fixed ones have v = 0), then f = r(q); f_old keeps the previous f.
static void adr_move(const StaticProblem& pb, std::vector<double>& q, const std::vector<double>& v,
                     std::vector<double>& f, std::vector<double>& f_old) {
  const std::int64_t n = pb.n_owned_dofs();
  for (std::int64_t i = 0; i < n; ++i) q[i] += v[i];
  std::swap(f, f_old);
  pb.residual(q.data(), f.data());
}

// Damping c from the local diagonal stiffness estimate ¹K_ii (Rayleigh quotient), then the
// velocity update.
static void adr_damp(const StaticProblem& pb, const std::vector<double>& lam,
                     const std::vector<double>& q, std::vector<double>& v,
                     const std::vector<double>& f, const std::vector<double>& f_old) {
  const std::int64_t n = pb.n_owned_dofs();
  double num = 0.0, den = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : num, den)
  for (std::int64_t i = 0; i < n; ++i) {
    if (pb.fixed[i] || v[i] == 0.0) continue;
    const double k1 = -(f[i] - f_old[i]) / (lam[i] * v[i]);
    num += q[i] * k1 * q[i];
    den += q[i] * q[i];
  }
  double nd[2] = {num, den};
  pb.sum(nd, 2);
  num = nd[0], den = nd[1];
  const double c = std::min((num > 0.0 && den > 0.0) ? 2.0 * std::sqrt(num / den) : 0.0, 1.99);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    v[i] = pb.fixed[i] ? 0.0 : ((2.0 - c) * v[i] + 2.0 * f[i] / lam[i]) / (2.0 + c);
}

SolveResult solve_adr(const StaticProblem& problem, const SolverSettings& settings,
                      const ProgressFn& progress) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const std::int64_t n = problem.n_dofs();
  const std::vector<double> lam = adr_masses(problem);
  const long max_it = settings.max_iterations_for(SolverKind::adr);
  const double tol = settings.tolerance_for(SolverKind::adr);

  SolveResult res;
  res.solver = "adr";
  res.setup_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<double>& q = res.q;
  q = problem.initial_state();
  std::vector<double> f(n), f_old(n), v(n, 0.0);
  problem.residual(q.data(), f.data());
  const double r0 = problem.norm_free(f.data());
  if (r0 == 0.0) {
    res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return res;  // already in equilibrium
  }
  adr_start(problem, lam, f, v);
  auto last_report = Clock::now();
  double rel = 1.0;
  long it = 0;
  for (it = 1; it <= max_it; ++it) {
    adr_move(problem, q, v, f, f_old);
    rel = problem.norm_free(f.data()) / r0;
    if (!std::isfinite(rel))
      throw Error::collective(
          "solver", fmt::format("ADR diverged (NaN or Inf in the state) at iteration {}", it));
    if (rel <= tol) break;
    adr_damp(problem, lam, q, v, f, f_old);
    if (progress && settings.progress_interval_s > 0.0) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_report).count() >= settings.progress_interval_s) {
        const double el = std::chrono::duration<double>(now - t0).count();
        // The share done on a log scale of the residual (1 → tol), the usual linear rate.
        const double frac = std::clamp(std::log(rel) / std::log(tol), 1e-6, 1.0);
        progress(fmt::format("ADR  iteration {:>9}  residual {:.3e} (tolerance {:.1e})  {:.0f} "
                             "it/s, ETA {} (at the rate so far)",
                             it, rel, tol, it / std::max(el, 1e-9),
                             format_duration(el * (1.0 - frac) / frac)));
        last_report = now;
      }
    }
  }
  res.iterations = std::min(it, max_it);
  res.residual = rel;
  res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (rel > tol)
    throw Error("solver.max_iterations",
                fmt::format("ADR did not converge: relative residual {:.3e} after {} iterations "
                            "(tolerance {:.1e}); raise solver.max_iterations, loosen "
                            "solver.tolerance, or use solver.type: implicit",
                            rel, max_it, tol));
  return res;
}

AdrStepper::AdrStepper(const StaticProblem& problem)
    : q(problem.initial_state()), v(problem.n_dofs(), 0.0), lam_(adr_masses(problem)),
      f_(problem.n_dofs()), f_old_(problem.n_dofs()) {}

void AdrStepper::advance(const StaticProblem& pb, int iterations) {
  const std::int64_t n = pb.n_dofs();
  for (std::int64_t i = 0; i < n; ++i)
    if (pb.fixed[i]) q[i] = pb.prescribed[i], v[i] = 0.0;
  if (!started_) {
    pb.residual(q.data(), f_.data());
    adr_start(pb, lam_, f_, v);
    started_ = true;
  }
  for (int it = 0; it < iterations; ++it) {
    adr_move(pb, q, v, f_, f_old_);
    residual = pb.norm_free(f_.data());
    if (!std::isfinite(residual))
      throw Error::collective("solver", "ADR load stepping diverged (NaN or Inf in the state)");
    adr_damp(pb, lam_, q, v, f_, f_old_);
  }
}

}  // namespace pdshell
