// Stiffened and joined structures (docs/model.md §7): parts, joint points, smooth continuation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_util.hpp"

namespace pdshell {
namespace {

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// (a) A plate built as two coplanar parts along x = 1 gives the single plate's displacements.
TEST(Joints, TwoCoplanarPartsEqualOnePart) {
  const std::string mat = "material: {E: 200.0e9, nu: 0.3}\n";
  const std::string one = mat +
      "shell:\n  geometry: {type: plate, length: 2.0, width: 1.0, nx: 40, ny: 20}\n"
      "  thickness: 0.05\n  clamped: [left]\n"
      "loads:\n  - {type: edge_load, edge: right, force_per_length: [1.0e5, 0, -1.0e4]}\n";
  const std::string two = mat +
      "parts:\n"
      "  - {name: a, geometry: {type: plate, length: 1.0, width: 1.0, nx: 20, ny: 20},\n"
      "     thickness: 0.05, clamped: [left]}\n"
      "  - {name: b, geometry: {type: plate, length: 1.0, width: 1.0, nx: 20, ny: 20,\n"
      "     origin: [1.0, 0, 0]}, thickness: 0.05}\n"
      "loads:\n  - {type: edge_load, edge: b.right, force_per_length: [1.0e5, 0, -1.0e4]}\n";
  auto s1 = test::build(one), s2 = test::build(two);
  ASSERT_EQ(s1.model.n_points(), s2.model.n_points());
  EXPECT_EQ(s1.model.bonds().n_bonds(), s2.model.bonds().n_bonds());
  SolverSettings s;
  s.progress_interval_s = 0;
  s.tolerance = 1e-10;
  const auto r1 = solve_implicit(s1.problem(), s, nullptr);
  const auto r2 = solve_implicit(s2.problem(), s, nullptr);
  // Same points in the same order? Match by position.
  for (int d = 0; d < 6; ++d) {
    double num = 0, den = 0;
    for (Index p = 0; p < s1.model.n_points(); ++p) {
      const Vec3& x = s1.model.cloud().x[p];
      Index q = -1;
      for (Index k = 0; k < s2.model.n_points(); ++k)
        if ((s2.model.cloud().x[k] - x).norm() < 1e-9) q = k;
      ASSERT_GE(q, 0);
      num += std::pow(r1.q[6 * p + d] - r2.q[6 * q + d], 2);
      den += std::pow(r1.q[6 * p + d], 2);
    }
    EXPECT_LT(std::sqrt(num / den), 1e-3) << kDofNames[d];
  }
}

// A T-section: flange in the x–y plane, web in the x–z plane standing on the flange's middle row.
std::string t_joint_yaml(const std::string& extra) {
  return "material: {E: 200.0e9, nu: 0.3}\n"
         "parts:\n"
         "  - {name: flange, geometry: {type: plate, length: 1.0, width: 1.05, nx: 20, ny: 21},\n"
         "     thickness: 0.02}\n"
         "  - {name: web, geometry: {type: plate, length: 1.0, width: 0.3, nx: 20, ny: 6,\n"
         "     origin: [0, 0.525, 0], axis1: [1, 0, 0], axis2: [0, 0, 1], edge_rows: [bottom]},\n"
         "     thickness: 0.02}\n" +
         extra;
}

TEST(Joints, TJointHasSharedRow) {
  auto b = test::build(t_joint_yaml(""));
  int joints = 0;
  for (Index p = 0; p < b.model.n_points(); ++p)
    joints += b.model.cloud().owner_offset[p + 1] - b.model.cloud().owner_offset[p] > 1;
  EXPECT_EQ(joints, 20);  // one row of the web merged into the flange's middle row
  EXPECT_EQ(b.model.n_points(), 20 * 21 + 20 * 6 - 20);
}

// The output cells follow the merge: the web's bottom quads end on the flange's middle row, and
// every cell's points belong to its part.
TEST(Joints, TJointCellsFollowTheMerge) {
  auto b = test::build(t_joint_yaml(""));
  const auto& c = b.model.cloud();
  ASSERT_EQ(c.n_cells(), 19 * 20 + 19 * 5);
  std::vector<int> joint_corners(c.n_cells(), 0);
  for (Index k = 0; k < c.n_cells(); ++k)
    for (Index i = c.cell_offset[k]; i < c.cell_offset[k + 1]; ++i) {
      const Index p = c.cell_points[i];
      bool in_part = false;
      for (Index o = c.owner_offset[p]; o < c.owner_offset[p + 1]; ++o)
        in_part = in_part || c.owner_part[o] == c.cell_part[k];
      EXPECT_TRUE(in_part) << "cell " << k << " point " << p;
      joint_corners[k] += c.owner_offset[p + 1] - c.owner_offset[p] > 1;
    }
  // 19 web quads stand on the joint row (2 corners each); 2 x 19 flange quads touch it.
  EXPECT_EQ(std::count(joint_corners.begin(), joint_corners.end(), 2), 3 * 19);
}

// (b) Rigid translation and infinitesimal rigid rotation of a T-joint: no forces.
TEST(Joints, TJointRigidMotionIsForceFree) {
  auto b = test::build(t_joint_yaml(""));
  const auto& m = b.model;
  std::vector<double> q(m.n_dofs()), f(m.n_dofs());
  for (Index p = 0; p < m.n_points(); ++p)
    for (int a = 0; a < 3; ++a) q[6 * p + a] = 1e-3 * m.cloud().x[p][a];
  m.internal_forces(q.data(), f.data());
  const double fscale = max_abs(f);
  const Vec3 c(0.3, -0.2, 0.1), w(1e-3, -2e-3, 1.5e-3);
  for (Index p = 0; p < m.n_points(); ++p) {
    const Vec3 u = 1e-3 * c + w.cross(m.cloud().x[p]);
    for (int a = 0; a < 3; ++a) q[6 * p + a] = u[a], q[6 * p + 3 + a] = w[a];
  }
  m.internal_forces(q.data(), f.data());
  std::printf("[ joints   ] T-joint rigid force / strain force = %.2e\n", max_abs(f) / fscale);
  EXPECT_LT(max_abs(f) / fscale, 1e-10);
}

// (d) Two parts of different thickness in uniaxial tension: the end displacement of two springs
// in series, F L1 / (E W h1) + F L2 / (E W h2), within 2%. Symmetry planes (mirrored layers) on
// the left, bottom and top edges make the stress state uniaxial with free Poisson contraction;
// ν = 0 and the lattice correction make each part's modulus exact.
TEST(Joints, MixedThicknessSeriesSprings) {
  const double E = 200e9, h1 = 0.02, h2 = 0.01, L1 = 0.5, L2 = 0.5, p = 1e5;  // p: N/m
  const std::string sym = "supports: [{edge: bottom, mirror: [uy, rx, rz]}, "
                          "{edge: top, mirror: [uy, rx, rz]}";
  const std::string y =
      "material: {E: 200.0e9, nu: 0.0}\nmodel: {lattice_correction: true}\n"
      "parts:\n"
      "  - {name: a, geometry: {type: plate, length: 0.5, width: 0.5, nx: 25, ny: 25},\n"
      "     thickness: 0.02, " + sym + ", {edge: left, mirror: [ux, ry, rz]}]}\n"
      "  - {name: b, geometry: {type: plate, length: 0.5, width: 0.5, nx: 25, ny: 25,\n"
      "     origin: [0.5, 0, 0]}, thickness: 0.01, " + sym + "]}\n"
      "constraints:\n  - {set: all, dofs: [uz, rx, ry]}\n"
      "loads:\n  - {type: edge_load, edge: b.right, force_per_length: [1.0e5, 0, 0]}\n";
  auto b = test::build(y);
  SolverSettings s;
  s.progress_interval_s = 0;
  const auto r = solve_implicit(b.problem(), s, nullptr);
  double u_end = 0;
  int n = 0;
  for (Index P : b.c.cloud.sets.at("b.right")) u_end += r.q[6 * P], ++n;
  u_end /= n;
  const double dx = 0.02;  // the loaded row sits half a spacing inside x = L1 + L2
  const double expected = p * L1 / (E * h1) + p * (L2 - dx / 2) / (E * h2);
  std::printf("[ joints   ] series springs: u_end = %.5e, expected %.5e (ratio %.4f)\n", u_end,
              expected, u_end / expected);
  EXPECT_NEAR(u_end / expected, 1.0, 0.02);
}

// A pressure given for one part (`set: panel`) loads only that part's surface: at the joint
// points the stringers' owners get nothing. Its resultant is p Σ A n over the panel's owners,
// and the symmetric panel (θ = 75..105°, stringers at ±y) carries no lateral force. (Before, the
// stringers' owners of the joint points were loaded too: 2 % of the resultant sideways.)
TEST(Joints, PressureLoadsOnlyItsPart) {
  auto b = test::build_file("examples/03_stiffened_panel/case.yaml",
                      {"parts.0.geometry.n_axial=30", "parts.0.geometry.n_hoop=30",
                       "parts.1.geometry.nx=30", "parts.2.geometry.nx=30", "parts.3.geometry.nx=30",
                       "parts.4.geometry.nx=30", "parts.1.geometry.ny=3", "parts.2.geometry.ny=3",
                       "parts.3.geometry.ny=3", "parts.4.geometry.ny=3"});
  const PointCloud& cl = b.c.cloud;
  Vec3 total = Vec3::Zero(), expected = Vec3::Zero();
  for (Index p = 0; p < cl.n_points(); ++p)
    for (int a = 0; a < 3; ++a) total[a] += b.c.f_ext[kDofsPerPoint * p + a];
  Index joint_owners = 0;
  for (Index o = 0; o < cl.n_owners(); ++o) {
    const Index p = cl.owner_point[o];
    if (cl.owner_offset[p + 1] - cl.owner_offset[p] > 1 && cl.owner_part[o] != 0) ++joint_owners;
    if (cl.owner_part[o] == 0 && !cl.fictitious[p]) expected += -1.0e6 * cl.owner_area[o] * cl.owner_normal[o];
  }
  ASSERT_GT(joint_owners, 0);  // the case has joint points
  EXPECT_LT((total - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT(std::abs(total[1]), 1e-9 * total.norm());  // no lateral force
  EXPECT_LT(std::abs(total[0]), 1e-9 * total.norm());  // nor an axial one
}

}  // namespace
}  // namespace pdshell
