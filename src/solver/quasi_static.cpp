// Quasi-static loading with irreversible bond breaking: step, equilibrate, break, repeat.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "solver/static_problem.hpp"

namespace pdshell {
SolveResult solve_quasi_static(const StaticProblem& problem, ShellModel& model,
                               const SolverSettings& inner, const QuasiStaticSettings& qs,
                               const ProgressFn& progress, std::vector<HistoryRow>* rows) {
  if (problem.model != &model) throw Error("solver", "internal: quasi-static model mismatch");
  if (qs.history.size() < 2 || qs.steps < 1)
    throw Error("solver.history", "needs at least two (time, factor) points and one step");
  const auto t0 = std::chrono::steady_clock::now();
  SolverSettings in = inner;
  in.type = qs.inner;
  in.progress_interval_s = 0.0;
  const double ta = qs.history.front().first, tb = qs.history.back().first;
  SolveResult res;
  std::int64_t broken = 0;
  for (auto s : model.bonds().intact) broken += s == 0;
  const std::int64_t n = problem.n_dofs();
  for (int step = 1; step <= qs.steps; ++step) {
    const double t = ta + (tb - ta) * step / qs.steps;
    const double lam = history_factor(qs.history, t);
    StaticProblem pb = problem;
    for (std::int64_t i = 0; i < n; ++i) {
      pb.f_ext[i] *= lam;
      pb.prescribed[i] *= lam;
    }
    std::int64_t new_broken = 0;
    long iterations = 0;
    for (int round = 0; round < qs.max_rounds; ++round) {
      // A point that has lost every bond is detached material: its DOFs are held where they are
      // (it carries no load), which keeps the equilibrium problem well posed.
      const auto& cl = model.cloud();
      const auto& bd = model.bonds();
      for (Index p = 0; p < model.n_points(); ++p) {
        bool any = false;
        for (Index k = cl.owner_offset[p]; k < cl.owner_offset[p + 1] && !any; ++k)
          for (BondIndex i = bd.offset[k]; i < bd.offset[k + 1] && !any; ++i) any = bd.intact[i];
        if (any) continue;
        for (int a = 0; a < kDofsPerPoint; ++a) {
          const std::int64_t d = std::int64_t{kDofsPerPoint} * p + a;
          if (!pb.fixed[d]) pb.fixed[d] = 1, pb.prescribed[d] = res.q.empty() ? 0.0 : res.q[d];
        }
      }
      try {
        res = solve_static(pb, in, nullptr);
      } catch (const Error& e) {
        throw Error(e.where(), fmt::format("{} — at quasi-static step {} (factor {:.4g}) with {} "
                                           "broken bonds: the cracked structure may have come "
                                           "apart into pieces that nothing holds",
                                           e.reason(), step, lam, broken + new_broken));
      }
      iterations += res.iterations;
      const std::int64_t nb = model.break_overstressed_bonds(res.q.data());
      new_broken += nb;
      if (nb == 0) break;
      if (round + 1 == qs.max_rounds && progress)
        progress(fmt::format("quasi-static: step {} still breaking after {} rounds", step,
                             qs.max_rounds));
    }
    broken += new_broken;
    HistoryRow row;
    row.step = step;
    row.time = t;
    row.factor = lam;
    row.broken = broken;
    row.new_broken = new_broken;
    const auto phi = model.damage();
    for (Index p = 0; p < model.n_points(); ++p)
      if (!model.cloud().fictitious[p]) row.max_damage = std::max(row.max_damage, phi[p]);
    std::vector<double> f(n);
    model.internal_forces(res.q.data(), f.data());
    for (std::int64_t i = 0; i < n; ++i) {
      if (i % kDofsPerPoint >= 3) continue;
      // Reaction at the driven DOFs (prescribed non-zero: the grips of displacement control).
      if (problem.fixed[i] && problem.prescribed[i] != 0.0) row.reaction[i % kDofsPerPoint] -= f[i];
      row.applied[i % kDofsPerPoint] += pb.f_ext[i];
    }
    if (rows) rows->push_back(row);
    if (progress)
      progress(fmt::format("quasi-static step {:>4}/{}  factor {:.4g}  broken bonds {} (+{})  "
                           "max damage {:.3f}  {} iterations",
                           step, qs.steps, lam, broken, new_broken, row.max_damage, iterations));
  }
  res.solver = "quasi_static/" + qs.inner;
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace pdshell
