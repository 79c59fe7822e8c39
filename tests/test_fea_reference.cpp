// (g) PD against an independent FEA reference: CalculiX S8R shells for the seed's §7.1
// (tools/fea/flat_shell_ccx.py wrote tests/reference/*.csv). Relative L2 errors over the
// material points, the FEA field interpolated bilinearly on its corner-node grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "io/csv.hpp"
#include "test_util.hpp"

#ifndef PDSHELL_SOURCE_DIR
#define PDSHELL_SOURCE_DIR "."
#endif

namespace pdshell {
namespace {

const std::string kRoot = PDSHELL_SOURCE_DIR;

// A field on the regular grid of a reference CSV (sorted by y, then x).
struct GridField {
  std::vector<double> xs, ys;
  const CsvTable* table;
  double at(const std::string& name, double x, double y) const {
    const auto& v = table->col(name);
    const std::size_t nx = xs.size();
    auto cell = [](const std::vector<double>& g, double t) {
      std::size_t i = std::upper_bound(g.begin(), g.end(), t) - g.begin();
      return std::min(std::max<std::size_t>(i, 1), g.size() - 1) - 1;
    };
    const std::size_t i = cell(xs, x), j = cell(ys, y);
    const double tx = (x - xs[i]) / (xs[i + 1] - xs[i]), ty = (y - ys[j]) / (ys[j + 1] - ys[j]);
    auto F = [&](std::size_t a, std::size_t b) { return v[b * nx + a]; };
    return (1 - tx) * (1 - ty) * F(i, j) + tx * (1 - ty) * F(i + 1, j) +
           (1 - tx) * ty * F(i, j + 1) + tx * ty * F(i + 1, j + 1);
  }
};

GridField grid_of(const CsvTable& t) {
  GridField g;
  g.table = &t;
  for (double x : t.col("x"))
    if (g.xs.empty() || x > g.xs.back()) g.xs.push_back(x);
  g.ys = t.col("y");
  std::sort(g.ys.begin(), g.ys.end());
  g.ys.erase(std::unique(g.ys.begin(), g.ys.end()), g.ys.end());
  EXPECT_EQ(g.xs.size() * g.ys.size(), t.n_rows()) << "reference is not a regular grid";
  return g;
}

std::vector<double> errors_against(const std::string& example, const std::string& reference,
                                   int n) {
  auto b = test::build_file("examples/01_flat_shell/" + example,
                            {"shell.geometry.nx=" + std::to_string(n),
                             "shell.geometry.ny=" + std::to_string(n)});
  SolverSettings s;
  s.progress_interval_s = 0;
  const SolveResult r = solve_implicit(b.problem(), s, nullptr);
  const CsvTable ref = read_csv(kRoot + "/tests/reference/" + reference);
  const GridField g = grid_of(ref);
  std::vector<double> err(6);
  for (int d = 0; d < 6; ++d) {
    double num = 0, den = 0;
    for (Index p = 0; p < b.model.n_points(); ++p) {
      if (b.model.cloud().fictitious[p]) continue;
      const Vec3& x = b.model.cloud().x[p];
      const double fe = g.at(kDofNames[d], x[0], x[1]);
      num += std::pow(r.q[6 * p + d] - fe, 2);
      den += fe * fe;
    }
    err[d] = std::sqrt(num / den);
    std::printf("[ fea      ] %s %dx%d %s relative L2 error %.4f\n", example.c_str(), n, n,
                kDofNames[d], err[d]);
  }
  return err;
}

TEST(FeaReference, FlatShell50AgreesWithCalculix) {
  const auto e = errors_against("case.yaml", "flat_shell_L10_ccx.csv", 50);
  EXPECT_LT(e[2], 0.05) << "uz";
  EXPECT_LT(e[0], 0.05) << "ux";
}

TEST(FeaReference, ThinFlatShell50AgreesWithCalculix) {
  const auto e = errors_against("thin.yaml", "flat_shell_L100_ccx.csv", 50);
  EXPECT_LT(e[2], 0.05) << "uz";
  EXPECT_LT(e[0], 0.05) << "ux";
}

}  // namespace
}  // namespace pdshell

namespace pdshell {
namespace {

// Issue 3 (c): the frame machinery leaves flat-shell results unchanged: §7.1 at 20×20 against the
// PD solution committed before curved shells existed (tests/reference/flat_shell_pd_20x20.csv).
TEST(FlatRegression, UnchangedByFrameMachinery) {
  auto b = test::build_file("examples/01_flat_shell/case.yaml",
                            {"shell.geometry.nx=20", "shell.geometry.ny=20",
                             "model.formulation=seed"});
  SolverSettings s;
  s.progress_interval_s = 0;
  s.tolerance = 1e-12;
  const SolveResult r = solve_implicit(b.problem(), s, nullptr);
  const CsvTable ref = read_csv(kRoot + "/tests/reference/flat_shell_pd_20x20.csv");
  ASSERT_EQ(ref.n_rows(), 400u);
  std::size_t row = 0;
  double err[6] = {0, 0, 0, 0, 0, 0}, mag[6] = {0, 0, 0, 0, 0, 0};
  for (Index p = 0; p < b.model.n_points(); ++p) {
    if (b.model.cloud().fictitious[p]) continue;
    ASSERT_NEAR(ref.col("x")[row], b.model.cloud().x[p][0], 1e-12);
    ASSERT_NEAR(ref.col("y")[row], b.model.cloud().x[p][1], 1e-12);
    for (int d = 0; d < 6; ++d) {
      err[d] = std::max(err[d], std::abs(r.q[6 * p + d] - ref.col(kDofNames[d])[row]));
      mag[d] = std::max(mag[d], std::abs(ref.col(kDofNames[d])[row]));
    }
    ++row;
  }
  for (int d = 0; d < 6; ++d) EXPECT_LT(err[d] / mag[d], 1e-8) << kDofNames[d];
}

}  // namespace
}  // namespace pdshell

namespace pdshell {
namespace {

// Issue 3 (e): §7.2 with R = 3 against CalculiX (tools/fea/curved_panel_ccx.py): uz relative L2
// error below 5% at 75 × 75. The reference grid is regular in (x, θ); PD points are located by
// x and θ = atan2(z, y).
double curved_error(const std::string& example, const std::string& reference, int na, int nh,
                    int dof) {
  auto b = test::build_file("examples/02_curved_panel/" + example,
                            {"shell.geometry.n_axial=" + std::to_string(na),
                             "shell.geometry.n_hoop=" + std::to_string(nh)});
  SolverSettings s;
  s.progress_interval_s = 0;
  const SolveResult r = solve_implicit(b.problem(), s, nullptr);
  CsvTable ref = read_csv(kRoot + "/tests/reference/" + reference);
  // Re-key the table as a regular (x, θ) grid: GridField reads columns "x" and "y".
  CsvTable grid;
  grid.columns = {"x", "y", kDofNames[dof]};
  grid.cols = {ref.col("x"), ref.col("theta_deg"), ref.col(kDofNames[dof])};
  const GridField g = grid_of(grid);
  double num = 0, den = 0;
  for (Index p = 0; p < b.model.n_points(); ++p) {
    if (b.model.cloud().fictitious[p]) continue;
    const Vec3& x = b.model.cloud().x[p];
    const double th = std::atan2(x[2], x[1]) * 180.0 / 3.14159265358979323846;
    const double fe = g.at(kDofNames[dof], x[0], th);
    num += std::pow(r.q[6 * p + dof] - fe, 2);
    den += fe * fe;
  }
  const double e = std::sqrt(num / den);
  std::printf("[ fea      ] %s %dx%d %s relative L2 error %.4f\n", example.c_str(), na, nh,
              kDofNames[dof], e);
  return e;
}

TEST(FeaReference, CurvedPanelR3At75AgreesWithCalculix) {
  EXPECT_LT(curved_error("case.yaml", "curved_panel_R3_ccx.csv", 75, 75, 2), 0.05);
}

}  // namespace
}  // namespace pdshell
