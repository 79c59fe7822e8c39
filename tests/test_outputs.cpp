// Engineering outputs: stress resultants from the bond measures (model/resultants.hpp) and
// support reactions (solver/reactions.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "model/resultants.hpp"
#include "solver/reactions.hpp"
#include "test_util.hpp"

namespace pdshell {
namespace {

using test::build;
using test::plate_yaml;

// The static solution with the ghosts' DOFs filled in (what resultants and reactions read).
std::vector<double> solved_expanded(const StaticProblem& pb, const SolverSettings& settings) {
  std::vector<double> q = solve_static(pb, settings, nullptr).q;
  pb.expand(q.data());
  return q;
}

constexpr double kE = 200.0e9, kNu = 0.3, kH = 0.01;

double field(const Resultants& r, Index p, int f) {
  return r.values[std::size_t(Resultants::kFields) * p + f];
}

// Every material point, interior, edge and corner, recovers a homogeneous field exactly.
void expect_uniform(const test::Built& b, const std::vector<double>& q, const double (&want)[8]) {
  const Resultants r = compute_resultants(b.model, q.data());
  double scale = 0.0;
  for (double w : want) scale = std::max(scale, std::abs(w));
  int checked = 0;
  for (Index p = 0; p < b.model.n_points(); ++p) {
    if (b.model.cloud().fictitious[p]) continue;
    for (int f = 0; f < 8; ++f) ASSERT_NEAR(field(r, p, f), want[f], 1e-9 * scale) << "point " << p << " field " << Resultants::kNames[f];
    ++checked;
  }
  EXPECT_EQ(checked, 12 * 12);
}

TEST(Resultants, HomogeneousMembraneStrain) {
  const auto b = build(plate_yaml(12, 0.12, kH, kNu));
  const double exx = 1e-4, eyy = -3e-5, exy = 2e-5;  // tensor shear strain ε12
  std::vector<double> q(b.model.n_dofs(), 0.0);
  for (Index p = 0; p < b.model.n_points(); ++p) {
    const Vec3& x = b.model.cloud().x[p];
    q[6 * p] = exx * x[0] + exy * x[1];
    q[6 * p + 1] = exy * x[0] + eyy * x[1];
  }
  const double C = kE * kH / (1 - kNu * kNu), G = kE / (2 * (1 + kNu));
  const double want[8] = {C * (exx + kNu * eyy), C * (eyy + kNu * exx), 2 * G * kH * exy, 0, 0, 0, 0, 0};
  expect_uniform(b, q, want);
  // The faces carry the membrane stress: von Mises of (σ11, σ22, σ12).
  const Resultants r = compute_resultants(b.model, q.data());
  const double s1 = want[0] / kH, s2 = want[1] / kH, s12 = want[2] / kH;
  const double vm = std::sqrt(s1 * s1 - s1 * s2 + s2 * s2 + 3 * s12 * s12);
  EXPECT_NEAR(field(r, 40, 8), vm, 1e-9 * vm);
  EXPECT_NEAR(field(r, 40, 9), vm, 1e-9 * vm);
}

TEST(Resultants, HomogeneousCurvatureWithoutShear) {
  const auto b = build(plate_yaml(12, 0.12, kH, kNu));
  const double k11 = 2e-3, k22 = -1e-3, k12 = 5e-4;  // β = r × n = κ x, w with ∇w = −β
  std::vector<double> q(b.model.n_dofs(), 0.0);
  for (Index p = 0; p < b.model.n_points(); ++p) {
    const double x = b.model.cloud().x[p][0], y = b.model.cloud().x[p][1];
    q[6 * p + 2] = -0.5 * (k11 * x * x + 2 * k12 * x * y + k22 * y * y);
    q[6 * p + 4] = k11 * x + k12 * y;     // ry = β1
    q[6 * p + 3] = -(k12 * x + k22 * y);  // rx = −β2
  }
  const double D = kE * kH * kH * kH / (12 * (1 - kNu * kNu)), G = kE / (2 * (1 + kNu));
  const double want[8] = {0, 0, 0, D * (k11 + kNu * k22), D * (k22 + kNu * k11),
                          2 * G * kH * kH * kH / 12 * k12, 0, 0};
  expect_uniform(b, q, want);
  // Top and bottom faces: equal and opposite bending stress, the same von Mises stress.
  const Resultants r = compute_resultants(b.model, q.data());
  const double s1 = 6 * want[3] / (kH * kH), s2 = 6 * want[4] / (kH * kH), s12 = 6 * want[5] / (kH * kH);
  const double vm = std::sqrt(s1 * s1 - s1 * s2 + s2 * s2 + 3 * s12 * s12);
  EXPECT_NEAR(field(r, 50, 8), vm, 1e-9 * vm);
  EXPECT_NEAR(field(r, 50, 9), vm, 1e-9 * vm);
}

// Q is the equilibrium shear ∂M_ab/∂x_b: zero under a homogeneous curvature (above), and the
// slope of a linearly varying moment: w = −c x³/6 with β = −∇w gives κ11 = c x, M11 = D c x,
// Q1 = D c. Exact where the families are full (M, at least δ from the edges) and so are the
// neighbours' (Q, 2δ); nearer, a truncated family sees its bonds' mean position, not its own.
TEST(Resultants, LinearMomentGivesItsSlopeAsShear) {
  const auto b = build(plate_yaml(24, 0.24, kH, kNu));
  const double c = 0.5;
  std::vector<double> q(b.model.n_dofs(), 0.0);
  for (Index p = 0; p < b.model.n_points(); ++p) {
    const double x = b.model.cloud().x[p][0];
    q[6 * p + 2] = -c * x * x * x / 6.0;
    q[6 * p + 4] = c * x * x / 2.0;  // ry = β1 = −∂w/∂x
  }
  const Resultants r = compute_resultants(b.model, q.data());
  const double D = kE * kH * kH * kH / (12 * (1 - kNu * kNu));
  const double delta = 3.015 * 0.01;
  int n = 0;
  for (Index p = 0; p < b.model.n_points(); ++p) {
    const double x = b.model.cloud().x[p][0], y = b.model.cloud().x[p][1];
    const double edge = std::min({x, y, 0.24 - x, 0.24 - y});
    if (b.model.cloud().fictitious[p] || edge < delta) continue;
    ASSERT_NEAR(field(r, p, 3), D * c * x, 1e-9 * D * c * 0.24) << "point " << p;
    if (edge < 2 * delta) continue;
    ASSERT_NEAR(field(r, p, 6), D * c, 1e-9 * D * c) << "point " << p;
    ASSERT_NEAR(field(r, p, 7), 0.0, 1e-9 * D * c) << "point " << p;
    ++n;
  }
  EXPECT_EQ(n, 12 * 12);
}

TEST(Resultants, FreeThermalExpansionIsStressFree) {
  const double alpha = 1.2e-5, T = 80.0;
  const auto b = build(plate_yaml(12, 0.12, kH, kNu, "temperature: 80\n", "[]", alpha));
  std::vector<double> q(b.model.n_dofs(), 0.0);
  for (Index p = 0; p < b.model.n_points(); ++p)
    for (int a = 0; a < 2; ++a) q[6 * p + a] = alpha * T * b.model.cloud().x[p][a];
  const Resultants r = compute_resultants(b.model, q.data());
  const double scale = kE * kH * alpha * T;
  for (Index p = 0; p < b.model.n_points(); ++p)
    for (int f = 0; f < 3; ++f) ASSERT_NEAR(field(r, p, f), 0.0, 1e-9 * scale);
}

// A cantilever strip under a tip line load P [N/m], ν = 0 (no anticlastic twist): beam statics
// gives M11(x) = −P (L − x) and Q1 = dM11/dx = P. Along the middle of the strip, away from the
// clamp and the tip, the resultants of the PD solution follow them to the model's accuracy:
// with the lattice correction 1.0 % in M11 and 1.6 % in Q1 (measured); the seed's lattice
// (W_pd/W = 1.075 in uniaxial bending at ν = 0) gives M11 6.5 % low.
TEST(Resultants, CantileverFollowsStatics) {
  const double L = 1.0, W = 0.2, P = -1.0e4;
  const std::string yaml =
      "material: {E: 200.0e9, nu: 0.0}\n"
      "model: {lattice_correction: true}\n"
      "shell:\n  geometry: {type: plate, length: 1.0, width: 0.2, nx: 100, ny: 20}\n"
      "  thickness: 0.02\n  clamped: [left]\n"
      "loads:\n  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e4]}\n"
      "solver: {type: implicit}\n";
  const auto b = build(yaml);
  const StaticProblem pb = b.problem();
  const std::vector<double> q = solved_expanded(pb, b.c.solver);
  const Resultants r = compute_resultants(b.model, q.data());
  double worst_m = 0.0, worst_q = 0.0;
  int n = 0;
  for (Index p = 0; p < b.model.n_points(); ++p) {
    const Vec3& x = b.model.cloud().x[p];
    if (b.model.cloud().fictitious[p] || x[0] < 0.2 * L || x[0] > 0.8 * L) continue;
    if (std::abs(x[1] - 0.5 * W) > 0.1 * W) continue;  // the middle rows
    // M11 = ∫σ11 z dz = −P (L − x): a downward tip load (P < 0) stretches the top face (z > 0).
    worst_m = std::max(worst_m, std::abs(field(r, p, 3) + P * (L - x[0])) / std::abs(P * L));
    worst_q = std::max(worst_q, std::abs(field(r, p, 6) - P) / std::abs(P));
    ++n;
  }
  ASSERT_GE(n, 4 * 60);
  std::printf("cantilever: worst |M11 - statics| / (P L) = %.4f, |Q1 - P| / P = %.4f over %d "
              "points\n", worst_m, worst_q, n);
  EXPECT_LT(worst_m, 0.02);
  EXPECT_LT(worst_q, 0.03);
}

// Σ reactions + Σ applied loads = 0 (force exactly; moment to the model's rotation invariance).
void expect_balance(const std::string& yaml, int expected_supports) {
  const auto b = build(yaml);
  const StaticProblem pb = b.problem();
  const std::vector<double> q = solved_expanded(pb, b.c.solver);
  const std::vector<Reaction> rs = compute_reactions(pb, q.data());
  const Reaction ap = applied_loads(pb);
  EXPECT_EQ(static_cast<int>(rs.size()), expected_supports);
  double F[3] = {ap.force[0], ap.force[1], ap.force[2]}, M[3] = {ap.moment[0], ap.moment[1], ap.moment[2]};
  double scale_f = 0.0, scale_m = 0.0;
  for (int a = 0; a < 3; ++a) scale_f += ap.force[a] * ap.force[a], scale_m += ap.moment[a] * ap.moment[a];
  for (const auto& r : rs)
    for (int a = 0; a < 3; ++a) F[a] += r.force[a], M[a] += r.moment[a];
  scale_f = std::sqrt(scale_f), scale_m = std::sqrt(scale_m);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(F[a], 0.0, 1e-7 * scale_f) << "force " << a;
    EXPECT_NEAR(M[a], 0.0, 1e-6 * scale_m) << "moment " << a;
  }
}

// Reactions use the variational forces (ShellModel::internal_forces_for_reactions): all of them
// with the corrected formulation's variational drilling term; without the seed's non-variational
// one (counting that one with kT = 1 left 11.7 N m of the in-plane load's 25 N m unbalanced).
TEST(Reactions, BalanceTheLoadsOnFixedLayers) {
  expect_balance(plate_yaml(20, 1.0, 0.05, 0.3,
                            "  supports: [{edge: left, dofs: [ux, uy, uz, rx, ry, rz]},\n"
                            "             {edge: right, dofs: [ux, uy, uz, rx, ry, rz]}]\n"
                            "loads:\n  - {type: pressure, value: 1.0e4}\n"
                            "  - {type: edge_load, edge: top, force_per_length: [1.0e3, 2.0e3, 0]}\n"
                            "solver: {type: implicit}\n"),
                 2);
}

// The same with the corrected default's mirrored clamps, and on the seed's formulation.
// With the shear correction the clamp images also carry the normal coupling (Ghost::coupling),
// whose forces fold onto the partners' rotations.
TEST(Reactions, BalanceTheLoadsOnClampsOfBothFormulations) {
  for (const char* f : {"corrected", "seed", "corrected, shear_correction: true, shear_stabilization: 0"})
    expect_balance(plate_yaml(20, 1.0, 0.05, 0.3,
                              std::string("model: {formulation: ") + f + "}\n"
                              "loads:\n  - {type: pressure, value: 1.0e4}\n"
                              "  - {type: edge_load, edge: top, force_per_length: [1.0e3, 2.0e3, 0]}\n"
                              "solver: {type: implicit}\n",
                              "[left, right]"),
                   2);
}

TEST(Reactions, BalanceTheLoadsOnMirroredLayersAndConstraints) {
  const std::string yaml =
      "material: {E: 200.0e9, nu: 0.3}\n"
      "shell:\n  geometry: {type: plate, length: 1.0, width: 1.0, nx: 20, ny: 20}\n"
      "  thickness: 0.05\n"
      "  supports: [{edge: left, mirror: [ux, uy, uz, rx, ry, rz]}]\n"
      "loads:\n  - {type: pressure, value: 1.0e4}\n"
      "constraints:\n  - {set: right, dofs: [uz]}\n"
      "solver: {type: implicit}\n";
  expect_balance(yaml, 2);
}

// The two clamps of a symmetric plate under a uniform pressure share the load equally.
TEST(Reactions, SymmetricClampsShareTheLoad) {
  const auto b = build(plate_yaml(20, 1.0, 0.05, 0.3,
                                  "loads:\n  - {type: pressure, value: 1.0e4}\nsolver: {type: implicit}\n",
                                  "[left, right]"));
  const StaticProblem pb = b.problem();
  const std::vector<double> q = solved_expanded(pb, b.c.solver);
  const auto rs = compute_reactions(pb, q.data());
  ASSERT_EQ(rs.size(), 2u);
  EXPECT_EQ(rs[0].name, "shell.left");
  EXPECT_EQ(rs[1].name, "shell.right");
  const double total = 1.0e4 * 1.0 * 1.0;
  EXPECT_NEAR(rs[0].force[2], -0.5 * total, 1e-6 * total);
  EXPECT_NEAR(rs[1].force[2], -0.5 * total, 1e-6 * total);
}

// A DOF's reaction belongs to the support that fixes it, not to the first support listing its
// point: an in-plane strip whose out-of-plane DOFs are all fixed by a first `set: all` entry
// (a common set-up) still reports each edge's in-plane reaction as that edge's own. (Grouped by
// point, the first entry took every reaction and the edges read 0.)
TEST(Reactions, EachFixedDofReportsToItsOwnSupport) {
  const std::string yaml =
      "material: {E: 200.0e9, nu: 0.3}\n"
      "shell:\n  geometry: {type: plate, length: 1.0, width: 0.2, nx: 20, ny: 4}\n"
      "  thickness: 0.01\n"
      "constraints:\n  - {set: all, dofs: [uz, rx, ry]}\n"
      "  - {set: left, dofs: [ux, uy]}\n"
      "  - {set: right, dofs: [ux], value: 1.0e-5}\n"
      "solver: {type: implicit}\n";
  const auto b = build(yaml);
  const StaticProblem pb = b.problem();
  const std::vector<double> q = solved_expanded(pb, b.c.solver);
  const auto rs = compute_reactions(pb, q.data());
  ASSERT_EQ(rs.size(), 3u);
  // The support pulling the right edge out pushes it along +x (a reaction is the support's force
  // on the body), the left edge's holds it back equally; the stretch loads no out-of-plane DOF.
  const double P = rs[2].force[0];
  EXPECT_GT(P, 0.0);
  EXPECT_GT(std::abs(P), 0.5 * 200.0e9 * 0.2 * 0.01 * 1.0e-5);  // at least half of E A ε
  EXPECT_NEAR(rs[1].force[0], -P, 1e-7 * std::abs(P));
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(rs[0].force[a], 0.0, 1e-7 * std::abs(P)) << a;
    EXPECT_NEAR(rs[0].force[a] + rs[1].force[a] + rs[2].force[a], 0.0, 1e-7 * std::abs(P)) << a;
  }
}

}  // namespace
}  // namespace pdshell
