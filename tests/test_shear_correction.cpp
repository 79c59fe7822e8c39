// The transverse shear correction (model.shear_correction, model/shear_correction.cpp) and the
// clamp image's normal coupling that goes with it (Ghost::coupling).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace pdshell {
namespace {

using test::build;
using test::plate_yaml;

// A cubic Kirchhoff field (r × n = −∇w, so γ's Mindlin shear w' + ψ is zero) with a varying
// curvature: the bond-averaged rotation gives every bond a parasitic shear −ξ² w'''/12, which
// the correction removes in every family, the free edges' truncated ones included (their
// curvature fits take up K's gradient).
TEST(ShearCorrection, CubicKirchhoffFieldHasNoShearEnergy) {
  auto energies = [](bool corrected, const std::vector<std::string>& sets) {
    const std::string model = std::string("model: {shear_stabilization: 0, shear_correction: ") +
                              (corrected ? "true" : "false") + "}\n";
    auto b = build(plate_yaml(31, 1.0, 0.01, 0.3, model), sets);
    std::vector<double> q(b.model.n_dofs(), 0.0);
    for (Index p = 0; p < b.model.n_points(); ++p) {
      const double X = b.model.cloud().x[p][0] - 0.3, Y = b.model.cloud().x[p][1] - 0.45;
      const double w = X * X * X + 0.5 * X * X * Y - 0.7 * Y * Y * Y + 0.3 * X * X;
      const double wx = 3 * X * X + X * Y + 0.6 * X, wy = 0.5 * X * X - 2.1 * Y * Y;
      q[6 * p + 2] = 1e-3 * w;
      q[6 * p + 3] = 1e-3 * wy;   // r_x = w_y
      q[6 * p + 4] = -1e-3 * wx;  // r_y = −w_x
    }
    return b.model.energy_density(q.data());
  };
  for (bool corrected : {false, true}) {
    const std::vector<double> W = energies(corrected, {});
    // The same without transverse shear stiffness: the difference is the shear energy.
    const std::vector<double> W0 = energies(corrected, {"material.ks=1e-12"});
    double worst = 0.0, centre = 0.0;
    for (std::size_t k = 0; k < W.size(); ++k) worst = std::max(worst, std::abs(W[k] - W0[k]) / W0[k]);
    const std::size_t mid = W.size() / 2;  // the centre of the 31 × 31 grid
    centre = std::abs(W[mid] - W0[mid]) / W0[mid];
    if (corrected) {
      EXPECT_LT(worst, 1e-9) << "shear / bending energy, worst owner";
    } else {
      EXPECT_GT(centre, 0.05) << "the uncorrected bond shear of a cubic field (measured 0.12)";
    }
  }
}

// The clamp image of a mirrored clamp (every DOF antisymmetric) with the correction: a clamped
// Kirchhoff field w = a x², r_y = −2 a x continues evenly (w_g = a x_g², no shear), while the
// rotations and in-plane displacements stay antisymmetric. Without the correction the image is
// the plain antisymmetric one (w_g = −a x_p²).
TEST(ShearCorrection, ClampImageContinuesAClampedKirchhoffFieldEvenly) {
  for (bool corrected : {false, true}) {
    const std::string model = std::string("model: {shear_correction: ") +
                              (corrected ? "true" : "false") + "}\n";
    auto b = build(plate_yaml(20, 1.0, 0.01, 0.3, model, "[left]"));
    const PointCloud& cl = b.model.cloud();
    ASSERT_FALSE(cl.ghosts.empty());
    const double a = 2e-3;
    std::vector<double> q(b.model.n_dofs(), 0.0);
    for (Index p = 0; p < b.model.n_points(); ++p) {
      const double x = cl.x[p][0];
      q[6 * p + 2] = a * x * x;
      q[6 * p + 4] = -2 * a * x;
    }
    const StaticProblem pb = b.problem();
    pb.expand(q.data());
    int checked = 0;
    for (const Ghost& g : cl.ghosts) {
      if (!(cl.x[g.point][1] > 0.1 && cl.x[g.point][1] < 0.9)) continue;  // one edge's images
      const double xg = cl.x[g.point][0], xp = cl.x[g.partner][0];
      EXPECT_LT(xg, 0.0);
      EXPECT_NEAR(q[6 * g.point + 2], corrected ? a * xg * xg : -a * xp * xp, 1e-15);
      EXPECT_NEAR(q[6 * g.point + 4], 2 * a * xp, 1e-15);  // r_y antisymmetric: −(−2 a x_p)
      EXPECT_EQ(g.coupled, corrected);
      ++checked;
    }
    EXPECT_GT(checked, 0);
  }
}

// Ghost::fold is the transpose of Ghost::expand, and Ghost::T their matrix, with the coupling.
TEST(ShearCorrection, CoupledGhostFoldsWithTheTransposeOfItsExpansion) {
  auto b = build(plate_yaml(12, 1.0, 0.01, 0.3, "model: {shear_correction: true}\n", "[left]"));
  const auto& ghosts = b.model.cloud().ghosts;
  const auto it = std::find_if(ghosts.begin(), ghosts.end(), [](const Ghost& g) { return g.coupled; });
  ASSERT_NE(it, ghosts.end());
  const Ghost& g = *it;
  for (int d = 0; d < 6; ++d) {
    double qp[6] = {}, qg[6] = {};
    qp[d] = 1.0;
    g.expand(qp, qg);
    for (int c = 0; c < 6; ++c) {
      EXPECT_DOUBLE_EQ(qg[c], g.T(c, d)) << c << " " << d;
      double fg[6] = {}, fp[6] = {};
      fg[c] = 1.0;
      g.fold(fg, fp);
      EXPECT_DOUBLE_EQ(fp[d], g.T(c, d)) << c << " " << d;
    }
  }
}

// Bonds that break change the curvature fits (cached per family while its intact bonds stay
// the same): a model whose fits were cached before the break gives the forces of a model that
// never had those bonds, and they stay −∇U.
TEST(ShearCorrection, CurvatureFitsFollowBrokenBonds) {
  const std::string yaml = plate_yaml(8, 0.6, 0.02, 0.3, "model: {shear_correction: true}\n");
  auto b = build(yaml), fresh = build(yaml);
  std::vector<double> q(b.model.n_dofs());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = 1e-3 * std::sin(0.37 * double(i) + 0.2);
  std::vector<double> f(b.model.n_dofs()), f_fresh(b.model.n_dofs());
  b.model.internal_forces(q.data(), f.data());  // fits cached with every bond intact
  // Every 7th bond, both directions (as break_overstressed_bonds does), in both models.
  for (ShellModel* m : {&b.model, &fresh.model}) {
    Bonds& bd = m->bonds();
    for (Index k = 0; k < m->cloud().n_owners(); ++k)
      for (BondIndex i = bd.offset[k]; i < bd.offset[k + 1]; ++i) {
        const Index j = bd.nbr[i];
        if (j < k || (i + k) % 7 != 0) continue;
        bd.intact[i] = 0;
        for (BondIndex r = bd.offset[j]; r < bd.offset[j + 1]; ++r)
          if (bd.nbr[r] == k) bd.intact[r] = 0;
      }
  }
  b.model.internal_forces(q.data(), f.data());
  fresh.model.internal_forces(q.data(), f_fresh.data());
  double fmax = 0.0, diff = 0.0, err = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i)
    fmax = std::max(fmax, std::abs(f[i])), diff = std::max(diff, std::abs(f[i] - f_fresh[i]));
  EXPECT_LT(diff / fmax, 1e-13) << "cached fits against fresh ones";
  const ShellModel& m = b.model;
  for (std::int64_t i = 0; i < m.n_dofs(); ++i) {
    auto qp = q, qm = q;
    qp[i] += 1e-4, qm[i] -= 1e-4;
    const double g = (m.strain_energy(qp.data()) - m.strain_energy(qm.data())) / 2e-4;
    err = std::max(err, std::abs(f[i] + g));
  }
  EXPECT_LT(err / fmax, 1e-6);
}

}  // namespace
}  // namespace pdshell
