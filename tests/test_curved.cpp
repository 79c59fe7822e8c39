// Curved shells (docs/model.md §6): rigid-body invariance of curved panels and closed cylinders,
// membrane response of a pressurised tube.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include <algorithm>

#include "core/error.hpp"
#include "test_util.hpp"

#ifndef PDSHELL_SOURCE_DIR
#define PDSHELL_SOURCE_DIR "."
#endif

namespace pdshell {
namespace {

std::string panel_yaml(int na, int nh, double R, const std::string& angle,
                       const std::string& extra = "", double h = 0.05) {
  return "material: {E: 200.0e9, nu: 0.3}\nshell:\n  geometry: {type: cylinder_panel, radius: " +
         test::num(R) + ", angle: " + angle + ", length: 1.0, n_axial: " + std::to_string(na) +
         ", n_hoop: " + std::to_string(nh) + "}\n  thickness: " + test::num(h) + "\n" + extra;
}

template <class F>
std::vector<double> field(const ShellModel& m, F f) {
  std::vector<double> q(m.n_dofs());
  for (Index p = 0; p < m.n_points(); ++p) f(m.cloud().x[p], &q[6 * p]);
  return q;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Force of rigid motion relative to the force of a unit-strain (1e-3) hoop-stretch field.
double rigid_residue(const ShellModel& m) {
  std::vector<double> f(m.n_dofs());
  auto qs = field(m, [](const Vec3& x, double* d) {  // uniform 1e-3 stretch in all directions
    for (int a = 0; a < 3; ++a) d[a] = 1e-3 * x[a], d[3 + a] = 0;
  });
  m.internal_forces(qs.data(), f.data());
  const double fscale = max_abs(f);
  const Vec3 c(0.3, -0.2, 0.1), w(1e-3, -2e-3, 1.5e-3);
  auto qr = field(m, [&](const Vec3& x, double* d) {
    const Vec3 u = 1e-3 * c + w.cross(x);
    for (int a = 0; a < 3; ++a) d[a] = u[a], d[3 + a] = w[a];
  });
  m.internal_forces(qr.data(), f.data());
  return max_abs(f) / fscale;
}

TEST(Curved, RigidMotionOfPanelIsForceFree) {
  auto b = test::build(panel_yaml(20, 20, 3.0, "[75, 90]"));
  EXPECT_FALSE(b.model.flat_frames());  // the kernel streams the stored bond frames
  const double r = rigid_residue(b.model);
  std::printf("[ rigid    ] curved panel R = 3: rigid force / strain force = %.2e\n", r);
  EXPECT_LT(r, 1e-10);
}

TEST(Curved, RigidMotionOfClosedCylinderIsForceFree) {
  auto b = test::build(panel_yaml(20, 48, 1.0, "[0, 360]"));
  // Closed: no seam, no duplicated points.
  EXPECT_EQ(b.model.n_points(), 20 * 48);
  const double r = rigid_residue(b.model);
  std::printf("[ rigid    ] closed cylinder R = 1: rigid force / strain force = %.2e\n", r);
  EXPECT_LT(r, 1e-10);
}

// A uniform normal displacement w of a cylinder gives the hoop strain w/R through the bond frames
// (membrane–bending coupling of curved shells, docs/model.md §6): the dilatation of an interior point.
TEST(Curved, NormalDisplacementGivesHoopStrain) {
  const double R = 2.0, w = 1e-4;
  // The seed's lattice sums (no lattice correction): θ ≈ 0.98 of the strain.
  auto b = test::build(panel_yaml(20, 250, R, "[0, 360]"), {"model.formulation=seed"});
  const auto& m = b.model;
  auto q = field(m, [&](const Vec3& x, double* d) {
    const Vec3 n = Vec3(0, x[1], x[2]).normalized();
    for (int a = 0; a < 3; ++a) d[a] = w * n[a], d[3 + a] = 0;
  });
  std::vector<double> th(m.cloud().n_owners()), thb(th.size());
  m.dilatations(q.data(), th.data(), thb.data());
  // Interior point (x near 0.5): θ ≈ 0.98 (ε_hoop) as on the flat lattice (docs/model.md §3).
  Index k = 0;
  for (Index o = 0; o < m.cloud().n_owners(); ++o)
    if (std::abs(m.cloud().x[m.cloud().owner_point[o]][0] - 0.5) <
        std::abs(m.cloud().x[m.cloud().owner_point[k]][0] - 0.5))
      k = o;
  EXPECT_NEAR(th[k] / (w / R), 0.98, 0.02);
}

// (b) A closed tube with open ends under internal pressure p: radial displacement p R² / (E h)
// within 2% away from the ends (with the lattice correction; the seed's uncorrected lattice is
// 4% stiff in uniaxial stress at ν = 0.3, docs/verification.md). Constraints only remove rigid motion and are exact by symmetry:
// hoop displacement zero on the four lines θ = 0°, 90°, 180°, 270°, ux = 0 on the middle ring.
TEST(Curved, PressurisedTubeRadialDisplacement) {
  const double R = 1.0, h = 0.05, E = 200e9, p = 1e6, L = 4.0;
  const int na = 41, nh = 64;
  const double dth = 360.0 / nh;
  const std::string extra =
      "loads:\n  - {type: pressure, value: " + test::num(p) + "}\n" +
      "constraints:\n"
      "  - {box: [[-1, 0.99, -0.01], [5, 1.01, 0.01]], dofs: [uz]}\n"
      "  - {box: [[-1, -1.01, -0.01], [5, -0.99, 0.01]], dofs: [uz]}\n"
      "  - {box: [[-1, -0.01, 0.99], [5, 0.01, 1.01]], dofs: [uy]}\n"
      "  - {box: [[-1, -0.01, -1.01], [5, 0.01, -0.99]], dofs: [uy]}\n"
      "  - {box: [[1.99, -2, -2], [2.01, 2, 2]], dofs: [ux]}\n";
  std::string y = "material: {E: 200.0e9, nu: 0.3}\nmodel: {lattice_correction: true}\nshell:\n  geometry: {type: cylinder_panel, "
                  "radius: 1.0, angle: [" + test::num(-dth / 2) + ", " + test::num(360 - dth / 2) +
                  "], length: 4.0, n_axial: 41, n_hoop: 64}\n  thickness: 0.05\n" + extra;
  auto b = test::build(y);
  ASSERT_EQ(b.model.n_points(), na * nh);
  SolverSettings s;
  s.progress_interval_s = 0;
  const SolveResult r = solve_implicit(b.problem(), s, nullptr);
  const double ur_exact = p * R * R / (E * h);
  double worst = 0;
  int n = 0;
  for (Index P = 0; P < b.model.n_points(); ++P) {
    const Vec3& x = b.model.cloud().x[P];
    if (std::abs(x[0] - L / 2) > 0.8) continue;
    const Vec3 nr = Vec3(0, x[1], x[2]).normalized();
    const double ur = Vec3(r.q[6 * P], r.q[6 * P + 1], r.q[6 * P + 2]).dot(nr);
    worst = std::max(worst, std::abs(ur / ur_exact - 1));
    ++n;
  }
  std::printf("[ tube     ] %d points within 0.8 of mid-length: max |u_r / (pR^2/Eh) - 1| = %.4f\n",
              n, worst);
  EXPECT_GT(n, 0);
  EXPECT_LT(worst, 0.02);
}

}  // namespace
}  // namespace pdshell

namespace pdshell {
namespace {

// Scordelis–Lo roof with mirrored-layer diaphragms: the free-edge mid-point deflection within 5%
// of 0.3024 at 91 × 64 points (measured 0.3035; 0.996 of it at 181 × 128, examples/02_scordelis_lo).
TEST(Curved, ScordelisLoRoofWithMirroredDiaphragms) {
  auto b = test::build_file("examples/02_scordelis_lo/case.yaml",
                            {"shell.geometry.n_axial=91", "shell.geometry.n_hoop=64"});
  EXPECT_FALSE(b.model.cloud().ghosts.empty());
  SolverSettings s;
  s.progress_interval_s = 0;
  const SolveResult r = solve_implicit(b.problem(), s, nullptr);
  // The three material points at mid-span (x = 25) nearest the free edge θ = 50°.
  std::vector<std::pair<double, double>> pts;  // (angle in degrees, −uz)
  for (Index p = 0; p < b.model.n_points(); ++p) {
    const Vec3& x = b.model.cloud().x[p];
    if (b.model.cloud().fictitious[p] || std::abs(x[0] - 25.0) > 1e-9) continue;
    pts.push_back({std::atan2(x[2], x[1]) * 180.0 / 3.14159265358979323846, -r.q[6 * p + 2]});
  }
  std::sort(pts.begin(), pts.end());
  ASSERT_GE(pts.size(), 3u);
  const double t = 50.0;
  double w = 0.0;  // Lagrange quadratic through the outermost three rows, at the edge
  for (int i = 0; i < 3; ++i) {
    double l = 1.0;
    for (int k = 0; k < 3; ++k)
      if (k != i) l *= (t - pts[k].first) / (pts[i].first - pts[k].first);
    w += l * pts[i].second;
  }
  std::printf("[ scordelis] 91 x 64: free-edge mid-point deflection %.4f (reference 0.3024)\n", w);
  EXPECT_NEAR(w / 0.3024, 1.0, 0.05);
}

}  // namespace
}  // namespace pdshell

namespace pdshell {
namespace {

double total_area(const PointCloud& c) {
  double a = 0;
  for (Index p = 0; p < c.n_points(); ++p)
    if (!c.fictitious[p]) a += c.owner_area[c.owner_offset[p]];
  return a;
}

// Surfaces of revolution: areas from the metric, a closed revolution without seam points, normals
// from r_φ × r_t (outward for a sphere whose profile runs from the south pole up).
TEST(Surfaces, RevolvedSphereAreaAndNormals) {
  Case c = read_case_text(
      "material: {E: 1.0e9, nu: 0.3}\nshell:\n  geometry: {type: revolution, r: \"sin(t)\", "
      "z: \"-cos(t)\", t: [0, 3.141592653589793], n_phi: 120, n_t: 60}\n  thickness: 0.01\n",
      "sphere.yaml");
  EXPECT_EQ(c.cloud.n_points(), 120 * 60);
  const double pi = 3.14159265358979323846;
  // Midpoint rule in t on sin t: relative error ≈ (Δt)²/24.
  EXPECT_NEAR(total_area(c.cloud) / (4 * pi), 1.0, 2e-4);
  for (Index p = 0; p < c.cloud.n_points(); ++p) {
    const Vec3 n = c.cloud.owner_normal[c.cloud.owner_offset[p]];
    EXPECT_NEAR(n.dot(c.cloud.x[p].normalized()), 1.0, 1e-6);
  }
  // No two points coincide (the seam of the closed direction is not duplicated).
  std::set<std::tuple<long, long, long>> seen;
  for (const auto& x : c.cloud.x)
    seen.insert({std::lround(x[0] * 1e7), std::lround(x[1] * 1e7), std::lround(x[2] * 1e7)});
  EXPECT_EQ(seen.size(), c.cloud.x.size());
}

// Parametric surfaces: a torus with both directions closed; area 4π² R a.
TEST(Surfaces, ParametricTorusArea) {
  Case c = read_case_text(
      "material: {E: 1.0e9, nu: 0.3}\nshell:\n  geometry: {type: parametric, "
      "x: \"(2 + 0.5*cos(t))*cos(s)\", y: \"(2 + 0.5*cos(t))*sin(s)\", z: \"0.5*sin(t)\", "
      "s: [0, 6.283185307179586], t: [0, 6.283185307179586], ns: 100, nt: 40, closed_s: true, "
      "closed_t: true}\n  thickness: 0.01\n",
      "torus.yaml");
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(total_area(c.cloud) / (4 * pi * pi * 2.0 * 0.5), 1.0, 1e-6);
  // A closed direction has no edges to clamp.
  try {
    read_case_text(
        "material: {E: 1.0e9, nu: 0.3}\nshell:\n  geometry: {type: parametric, x: \"cos(s)\", "
        "y: \"sin(s)\", z: \"t\", s: [0, 6.283185307179586], t: [0, 1], ns: 20, nt: 5, "
        "closed_s: true}\n  thickness: 0.01\n  clamped: [s_min]\n",
        "bad.yaml");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("closed direction"), std::string::npos) << e.what();
  }
}

// Pressure acts toward the normal: a cylinder with outward normals under positive pressure
// expands; the total force of a uniform pressure on a closed surface is zero.
TEST(Surfaces, PressureTowardTheNormal) {
  Case c = read_case_text(panel_yaml(10, 40, 1.0, "[0, 360]",
                                     "loads:\n  - {type: pressure, value: 1000}\n"),
                          "p.yaml");
  Vec3 sum = Vec3::Zero();
  double outward = 0;
  for (Index p = 0; p < c.cloud.n_points(); ++p) {
    const Vec3 f(c.f_ext[6 * p], c.f_ext[6 * p + 1], c.f_ext[6 * p + 2]);
    sum += f;
    outward += f.dot(Vec3(0, c.cloud.x[p][1], c.cloud.x[p][2]).normalized());
  }
  EXPECT_LT(sum.norm(), 1e-9 * outward);
  EXPECT_NEAR(outward, 1000 * total_area(c.cloud), 1e-9 * outward);
}

// A mirrored clamp along a cylinder panel's generator: each layer point is the antisymmetric
// image of its partner in surface components (normal, hoop, axial), so its displacement keeps
// pointing along its own normal, not along the partner's; fold is expand's transpose.
TEST(Curved, MirroredClampAlongAGeneratorFollowsTheSurfaceFrame) {
  const auto b = test::build(
      "material: {E: 200.0e9, nu: 0.3}\n"
      "shell:\n  geometry: {type: cylinder_panel, radius: 1.0, angle: [75.0, 90.0], length: 0.3,\n"
      "             n_axial: 12, n_hoop: 20}\n"
      "  thickness: 0.01\n"
      "  supports: [{edge: angle_min, mirror: [ux, uy, uz, rx, ry, rz]}]\n");
  const PointCloud& cl = b.model.cloud();
  ASSERT_FALSE(cl.ghosts.empty());
  int rotated = 0;
  for (const auto& g : cl.ghosts) {
    const Index op = cl.owner_offset[g.partner], og = cl.owner_offset[g.point];
    const Vec3 np = cl.owner_normal[op], tp = cl.owner_tangent[op], sp = np.cross(tp);
    const Vec3 ng = cl.owner_normal[og], tg = cl.owner_tangent[og], sg = ng.cross(tg);
    rotated += g.rotated;
    double qp[6], qg[6];
    const Vec3 u = 1.0 * np + 2.0 * tp + 3.0 * sp, r = -0.5 * np + 0.25 * tp + 4.0 * sp;
    for (int a = 0; a < 3; ++a) qp[a] = u[a], qp[3 + a] = r[a];
    g.expand(qp, qg);
    const Vec3 ug(qg[0], qg[1], qg[2]), rg(qg[3], qg[4], qg[5]);
    const Vec3 want_u = -(1.0 * ng + 2.0 * tg + 3.0 * sg), want_r = -(-0.5 * ng + 0.25 * tg + 4.0 * sg);
    EXPECT_LT((ug - want_u).norm(), 1e-12) << "ghost " << g.point;
    EXPECT_LT((rg - want_r).norm(), 1e-12) << "ghost " << g.point;
    // <T a, c> = <a, Tᵀ c>
    const double a6[6] = {0.3, -1.2, 0.7, 2.0, 0.1, -0.4}, c6[6] = {1.1, 0.5, -0.9, 0.2, -2.0, 0.6};
    double Ta[6], Tc[6] = {0, 0, 0, 0, 0, 0};
    g.expand(a6, Ta);
    g.fold(c6, Tc);
    double lhs = 0, rhs = 0;
    for (int k = 0; k < 6; ++k) lhs += Ta[k] * c6[k], rhs += a6[k] * Tc[k];
    EXPECT_NEAR(lhs, rhs, 1e-12);
  }
  EXPECT_EQ(rotated, static_cast<int>(cl.ghosts.size()));  // every layer point is off its partner's frame
}

}  // namespace
}  // namespace pdshell

namespace pdshell {
namespace {

// The curvature coupling (model.curvature_coupling): the assembled stiffness equals the kernel's
// Jacobian on a curved panel (the default, corrected formulation: ν = 1/3 has no bending
// dilatation terms, so the rotation rows are exact; ν = 0.2 no membrane ones with the variational
// drilling's a1 at drilling_factor 1, so the translation rows are), and flat parts get no k_n.
TEST(CurvatureCoupling, StiffnessMatchesKernelJacobian) {
  for (const auto& [nu, rows] : {std::pair{"0.3333333333333333", test::Rows::rotations},
                                 std::pair{"0.2", test::Rows::translations}}) {
    auto b = test::build(std::string("material: {E: 200.0e9, nu: ") + nu + "}\n"
                         "model: {drilling_factor: 1}\n"
                         "shell:\n  geometry: {type: cylinder_panel, radius: 0.5, angle: [60, 110], "
                         "length: 0.3, n_axial: 6, n_hoop: 7}\n  thickness: 0.05\n  clamped: [angle_min]\n");
    const auto& m = b.model;
    ASSERT_FALSE(m.bond_curvature().empty());
    double kmax = 0.0;
    for (double k : m.bond_curvature()) kmax = std::max(kmax, std::abs(k));
    EXPECT_NEAR(kmax, 1.0 / 0.5, 0.05);  // hoop bonds: k_n = 1/R
    EXPECT_LT(test::kernel_jacobian_error(m, rows), 1e-12) << "nu " << nu;
  }
  auto flat = test::build("material: {E: 200.0e9, nu: 0.3}\nmodel: {curvature_coupling: true}\n"
                          "shell:\n  geometry: {type: plate, length: 1, width: 1, nx: 5, ny: 5}\n"
                          "  thickness: 0.05\n");
  EXPECT_TRUE(flat.model.bond_curvature().empty());
}

// A curved cantilever strip (R = 1, h = 0.1, 15°, clamped at one end, a normal line load at the
// other): through the thickness the hoop fibres outside the mid-surface are longer, so the
// bending moment relieves the mid-surface hoop strain (ε = (N + M/R)/K, Flügge) and the tip's hoop
// displacement grows: here by 3.8 % (fixed-layer clamp, 8 × 30 points); on the examples' r1.yaml
// panel u_hoop moves from 8 % below the CalculiX reference to 1 % (docs/accuracy.md).
TEST(CurvatureCoupling, RaisesTheHoopDisplacementOfAThickCurvedCantilever) {
  auto tip_hoop = [](bool coupled) {
    auto b = test::build(std::string("material: {E: 200.0e9, nu: 0.27}\nmodel: {curvature_coupling: ") +
                         (coupled ? "true" : "false") +
                         "}\nshell:\n  geometry: {type: cylinder_panel, radius: 1.0, angle: [75, 90], "
                         "length: 0.2, n_axial: 8, n_hoop: 30}\n  thickness: 0.1\n"
                         "  clamped: [angle_min]\n"
                         "loads:\n  - {type: edge_load, edge: angle_max, force_per_length: [0, 0, -1.0e7]}\n");
    SolverSettings s;
    s.progress_interval_s = 0;
    const SolveResult r = solve_implicit(b.problem(), s, nullptr);
    double u = 0.0;
    int n = 0;
    for (Index P = 0; P < b.model.n_points(); ++P) {
      const Vec3& x = b.model.cloud().x[P];
      if (std::atan2(x[2], x[1]) < (90.0 - 0.5) * M_PI / 180.0) continue;
      const Vec3 th(0.0, -std::sin(std::atan2(x[2], x[1])), std::cos(std::atan2(x[2], x[1])));
      u += Vec3(r.q[6 * P], r.q[6 * P + 1], r.q[6 * P + 2]).dot(th), ++n;
    }
    return u / n;
  };
  const double u0 = tip_hoop(false), u1 = tip_hoop(true);
  std::printf("[ coupling ] tip hoop displacement %.4e without, %.4e with the coupling (ratio %.4f)\n",
              u0, u1, u1 / u0);
  EXPECT_GT(u0, 0.0);
  EXPECT_GT(u1 / u0, 1.02);
  EXPECT_LT(u1 / u0, 1.15);
}

}  // namespace
}  // namespace pdshell

namespace pdshell {
namespace {

// edge_load acts_at: edge puts the line load on the edge line: its moment about the origin is
// that of p × length at the edge (x = L on a plate, θ = 90° on a panel), not at the edge row
// half a cell inside; `row` (the seed's) loads the row's points only.
TEST(EdgeLoad, ActsOnTheEdgeLine) {
  for (const std::string geo : {"{type: plate, length: 1.0, width: 0.5, nx: 10, ny: 5}",
                                "{type: cylinder_panel, radius: 1.0, angle: [60, 90], length: 0.5, "
                                "n_axial: 5, n_hoop: 12}"}) {
    const bool plate = geo.find("plate") != std::string::npos;
    for (const std::string at : {"edge", "row"}) {
      auto b = test::build("material: {E: 200.0e9, nu: 0.3}\nshell:\n  geometry: " + geo +
                           "\n  thickness: 0.01\n  clamped: [" + (plate ? "left" : "angle_min") +
                           "]\nloads:\n  - {type: edge_load, edge: " + (plate ? "right" : "angle_max") +
                           ", force_per_length: [0, 0, -100.0], acts_at: " + at + "}\n");
      Vec3 F = Vec3::Zero(), M = Vec3::Zero();
      for (Index P = 0; P < b.model.n_points(); ++P) {
        const Vec3 f(&b.c.f_ext[6 * P]), m(&b.c.f_ext[6 * P + 3]);
        F += f, M += b.model.cloud().x[P].cross(f) + m;
      }
      // the resultant −100 N/m × 0.5 m along z on the edge line: plate (x = 1, y ∈ [0, 0.5],
      // z = 0): M = ∫ (1, y, 0) × (0, 0, −100) dy = (−12.5, 50, 0); panel (y = 0, z = 1,
      // x ∈ [0, 0.5]): M = ∫ (x, 0, 1) × (0, 0, −100) dx = (0, 12.5, 0)
      EXPECT_NEAR(F[2], -50.0, 1e-9);
      const Vec3 want = plate ? Vec3(-12.5, 50.0, 0.0) : Vec3(0.0, 12.5, 0.0);
      if (at == "edge") {
        EXPECT_NEAR(M[0], want[0], 1e-9) << geo;
        EXPECT_NEAR(M[1], want[1], 1e-9) << geo;
      } else if (plate) {
        EXPECT_NEAR(M[1], 50.0 * (1.0 - 0.05), 1e-9);  // the row at x = L − Δx/2
      }
    }
  }
}

}  // namespace
}  // namespace pdshell
