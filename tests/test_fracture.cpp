// Fracture validation (MODEL.md §8): Griffith's centre crack and the double-torsion plate against
// linear elastic fracture mechanics, and no growth below the threshold. Coarse resolutions; the
// resolution studies are in docs/verification.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "test_util.hpp"

namespace pdshell {
namespace {

std::vector<HistoryRow> run_history(test::Built& b) {
  SolverSettings s;
  s.progress_interval_s = 0;
  std::vector<HistoryRow> rows;
  const StaticProblem pb = b.problem();
  solve_quasi_static(pb, b.model, s, b.c.quasi_static, nullptr, &rows);
  return rows;
}

// (a) + (d): a centre crack 2a = 0.4 m in a 1 m wide, 1.5 m tall plate under displacement-
// controlled remote tension. Griffith with Feddersen's finite-width factor:
// σc = sqrt(E Gc / (π a)) / sqrt(sec(π a / W)). The PD crack starts to grow (first bond beyond
// the initial crack) within 10 % of σc, and nothing breaks below 0.8 σc.
TEST(Fracture, GriffithCentreCrack) {
  auto b = test::build_file("tests/data/griffith.yaml");
  const double E = 200e9, Gc = 1000.0, a = 0.2, W = 1.0, h = 0.01;
  const double pi = std::acos(-1.0);
  const double sigma_c = std::sqrt(E * Gc / (pi * a)) / std::sqrt(1.0 / std::cos(pi * a / W));
  const auto rows = run_history(b);
  ASSERT_GE(rows.size(), 10u);
  double onset = 0.0, before = 0.0, peak = 0.0;
  int below = 0;
  for (const auto& r : rows) {
    if (!r.equilibrium) continue;  // the stop row of a plate that came apart
    const double sigma = r.reaction[1] / (W * h);
    peak = std::max(peak, sigma);
    if (onset == 0.0 && r.crack_extension > 0.0) onset = sigma;
    if (onset == 0.0) before = sigma;
    if (sigma <= 0.8 * sigma_c) {
      ++below;
      EXPECT_EQ(r.crack_extension, 0.0) << "bonds broke at σ/σc = " << sigma / sigma_c;
    }
  }
  std::printf("[ griffith ] σc(LEFM) %.4g Pa; PD growth starts between %.4g and %.4g Pa "
              "(%.3f–%.3f σc), peak %.4g Pa (%.3f σc)\n",
              sigma_c, before, onset, before / sigma_c, onset / sigma_c, peak, peak / sigma_c);
  EXPECT_GE(below, 5) << "too few steps below 0.8 σc to check (d)";
  ASSERT_GT(onset, 0.0) << "the crack never grew";
  EXPECT_NEAR(onset / sigma_c, 1.0, 0.10);
  EXPECT_NEAR(before / sigma_c, 1.0, 0.10);
}

// (b) + (d): the double-torsion plate (seed §7.4) under displacement control, 30 × 90 points.
// LEFM: P = KIc / (Wm sqrt(3 (1 + ν) / (W t³ tn ψ))), ψ = 1 − 0.6302 τ + 1.20 τ exp(−π/τ),
// τ = 2t/W, Wm = the moment arm from the ball line to the load line of the actual points.
TEST(Fracture, DoubleTorsionSteadyLoad) {
  auto b = test::build_file("tests/data/double_torsion_displacement.yaml",
                            {"shell.geometry.nx=30", "shell.geometry.ny=90"});
  const auto& cl = b.model.cloud();
  // The load points are the ones with a prescribed non-zero uz; the balls the other uz-fixed ones.
  double x_load = 1e9, x_ball = 1e9;
  for (Index p = 0; p < b.model.n_points(); ++p) {
    const std::int64_t d = 6 * p + 2;
    if (!b.c.fixed[d] || cl.fictitious[p]) continue;
    const double x = cl.x[p][0];
    if (x > 0.03) continue;
    if (b.c.prescribed[d] != 0.0) x_load = std::min(x_load, x);
    else x_ball = std::min(x_ball, x);
  }
  const double Wm = x_load - x_ball;
  const double KIc = 0.644e6, nu = 0.24, W = 0.06, t = 0.005, tn = 0.00248;
  const double pi = std::acos(-1.0);
  const double tau = 2 * t / W;
  const double psi = 1 - 0.6302 * tau + 1.20 * tau * std::exp(-pi / tau);
  const double P_lefm = KIc / (Wm * std::sqrt(3 * (1 + nu) / (W * t * t * t * tn * psi)));

  const auto rows = run_history(b);
  std::vector<double> growing;  // loads of steps in which the crack grew inside the plate
  int below = 0;
  double prev_ext = 0.0;
  for (const auto& r : rows) {
    if (!r.equilibrium) continue;
    const double P = -r.reaction[2];
    std::printf("[ dt       ] step %d  P %.4g N  crack +%.4g m  tip y %.4g\n", r.step, P,
                r.crack_extension, r.has_tip ? r.tip[1] : 0.0);
    if (P < 0.8 * P_lefm && r.crack_extension == 0.0) ++below;
    if (P < 0.8 * P_lefm && prev_ext == 0.0)
      EXPECT_EQ(r.crack_extension, 0.0) << "bonds broke at P/P_LEFM = " << P / P_lefm;
    if (r.crack_extension > prev_ext && r.has_tip && r.tip[1] < 0.75 * 0.18 && P > 0.0)
      growing.push_back(P);
    prev_ext = r.crack_extension;
  }
  ASSERT_GE(growing.size(), 2u) << "no steady growth";
  std::sort(growing.begin(), growing.end());
  const double P_pd = growing[growing.size() / 2];
  std::printf("[ dt       ] Wm %.4g m, P(LEFM) %.4g N, PD steady load %.4g N (%+.1f %%)\n", Wm,
              P_lefm, P_pd, 100 * (P_pd / P_lefm - 1));
  EXPECT_GE(below, 3) << "too few steps below 0.8 P to check (d)";
  EXPECT_NEAR(P_pd / P_lefm, 1.0, 0.15);
  // Steady: the load hardly changes while the crack runs along the groove.
  EXPECT_LT((growing.back() - growing.front()) / P_pd, 0.10);
}

}  // namespace
}  // namespace pdshell
