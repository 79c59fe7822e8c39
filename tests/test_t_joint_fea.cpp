// PD against an independent FEA reference for a joined structure: the T bracket of
// examples/03b_t_joint against CalculiX S8R shells with shared junction nodes
// (tools/fea/t_bracket_ccx.py wrote tests/reference/t_bracket_ccx.csv; tools/fea/README.md,
// "T bracket", has the model, the mesh study and the choice of the comparison point).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>

#include "io/csv.hpp"
#include "test_util.hpp"

#ifndef PDSHELL_SOURCE_DIR
#define PDSHELL_SOURCE_DIR "."
#endif

namespace pdshell {
namespace {

const std::string kRoot = PDSHELL_SOURCE_DIR;
const Vec3 kProbe(0.99, 0.21, 0.18);  // the loaded material point (top of the web's free end)

// uz of the reference on the web plane y = 0.21 (its nodes form a regular (x, z) grid, the
// junction row z = 0 included), interpolated bilinearly at (x, z); exact at the nodes.
double fea_web_uz(const CsvTable& t, double x, double z) {
  const auto &X = t.col("x"), &Y = t.col("y"), &Z = t.col("z"), &UZ = t.col("uz");
  std::map<std::pair<double, double>, double> at;
  std::vector<double> xs, zs;
  for (size_t r = 0; r < t.n_rows(); ++r) {
    if (std::abs(Y[r] - 0.21) > 1e-9) continue;
    at[{X[r], Z[r]}] = UZ[r];
    xs.push_back(X[r]);
    zs.push_back(Z[r]);
  }
  for (auto* g : {&xs, &zs}) {
    std::sort(g->begin(), g->end());
    g->erase(std::unique(g->begin(), g->end()), g->end());
  }
  EXPECT_EQ(at.size(), xs.size() * zs.size()) << "web nodes of the reference are not a grid";
  auto cell = [](const std::vector<double>& g, double v) {
    size_t i = std::upper_bound(g.begin(), g.end(), v) - g.begin();
    return std::min(std::max<size_t>(i, 1), g.size() - 1) - 1;
  };
  const size_t i = cell(xs, x), k = cell(zs, z);
  const double tx = (x - xs[i]) / (xs[i + 1] - xs[i]), tz = (z - zs[k]) / (zs[k + 1] - zs[k]);
  auto F = [&](size_t a, size_t b) { return at.at({xs[a], zs[b]}); };
  return (1 - tx) * (1 - tz) * F(i, k) + tx * (1 - tz) * F(i + 1, k) + (1 - tx) * tz * F(i, k + 1) +
         tx * tz * F(i + 1, k + 1);
}

// PD uz at the material point nearest kProbe, for the case with `overrides` (--set syntax).
double pd_probe_uz(const std::vector<std::string>& overrides, const char* label) {
  auto b = test::build_file("examples/03b_t_joint/case.yaml", overrides);
  SolverSettings s;
  s.progress_interval_s = 0;
  const SolveResult r = solve_implicit(b.problem(), s, nullptr);
  Index best = -1;
  double dist = std::numeric_limits<double>::max();
  for (Index p = 0; p < b.model.n_points(); ++p) {
    if (b.model.cloud().fictitious[p]) continue;
    const double d = (b.model.cloud().x[p] - kProbe).norm();
    if (d < dist) dist = d, best = p;
  }
  EXPECT_LT(dist, 1e-9) << label << ": no material point at the probe (grid not aligned)";
  std::printf(
      "[ joint fea] PD %s: %td points (with fictitious), %ld GMRES iterations, "
      "uz(0.99, 0.21, 0.18) = %.5e m\n",
      label, static_cast<std::ptrdiff_t>(b.model.n_points()), r.iterations, r.q[6 * best + 2]);
  return r.q[6 * best + 2];
}

// uz at the loaded point, PD vs CalculiX, within 5%. The FEA spreads the 1 kN over the web
// square of side 0.02 around the loaded node (the case's PD cell; a point load on one node of
// ccx's expanded-solid shell gives a local term that grows without bound under refinement:
// README). Grids that keep the joint aligned with square cells: spacing 0.02/k m, flange
// 50k x 21k, web 50k x 10k, k odd (flange middle row at y = 0.21, web rows at z = 0.02 i/k with
// z = 0.18 a row, x = 0.99 a column). The case's own grid (k = 1) is about 16% too compliant
// and k = 3 still 5.0% (both printed, not asserted); k = 5 (spacing 0.004, 38500 material
// points, +3.6%) is asserted.
TEST(JointFea, TBracketTipAgreesWithCalculix) {
  const CsvTable ref = read_csv(kRoot + "/tests/reference/t_bracket_ccx.csv");
  const double fea = fea_web_uz(ref, kProbe[0], kProbe[2]);
  const double fea_corner = fea_web_uz(ref, 1.0, 0.2);
  std::printf(
      "[ joint fea] FEA (CalculiX S8R): uz(0.99, 0.21, 0.18) = %.5e m, "
      "uz(1.0, 0.21, 0.2) = %.5e m\n",
      fea, fea_corner);

  auto grid = [](int k) -> std::vector<std::string> {
    const std::string nx = std::to_string(50 * k);
    return {"parts.0.geometry.nx=" + nx, "parts.0.geometry.ny=" + std::to_string(21 * k),
            "parts.1.geometry.nx=" + nx, "parts.1.geometry.ny=" + std::to_string(10 * k)};
  };
  for (int k : {1, 3}) {
    const std::string label = "k = " + std::to_string(k);
    const double pd_k = pd_probe_uz(grid(k), label.c_str());
    std::printf("[ joint fea] %s: PD/FEA - 1 = %+.2f%% (not asserted)\n", label.c_str(),
                100 * (pd_k / fea - 1));
  }
  const double pd = pd_probe_uz(grid(5), "k = 5");
  const double rel = pd / fea - 1;
  std::printf("[ joint fea] k = 5: PD/FEA - 1 = %+.2f%%\n", 100 * rel);
  EXPECT_LT(fea, 0.0);
  EXPECT_LT(std::abs(rel), 0.05);
}

}  // namespace
}  // namespace pdshell
