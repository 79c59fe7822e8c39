// Physics checks of the shell kernel (docs/model.md §3–5): energy equivalence, variational forces,
// rigid-body invariance, free thermal expansion, drilling consistency, assembled stiffness.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "model/stiffness.hpp"
#include "test_util.hpp"

namespace pdshell {
namespace {

using test::build;
using test::Built;
using test::plate_yaml;

// Index of the point nearest to (x, y).
Index nearest(const ShellModel& m, double x, double y) {
  Index best = 0;
  double bd = 1e300;
  for (Index p = 0; p < m.n_points(); ++p) {
    const double d = std::hypot(m.cloud().x[p][0] - x, m.cloud().x[p][1] - y);
    if (d < bd) bd = d, best = p;
  }
  return best;
}

// Fills q from a field function of the reference position.
template <class F>
std::vector<double> field(const ShellModel& m, F f) {
  std::vector<double> q(m.n_dofs());
  for (Index p = 0; p < m.n_points(); ++p) f(m.cloud().x[p], &q[6 * p]);
  return q;
}

struct EnergyCase {
  const char* name;
  // displacement-gradient-like parameters
  double exx, eyy, gxy, kx, ky, kxy, gxz, gyz;
};

// Energy ratio W_pd / W_ccm at the owner nearest (px, py) of a 21x21 plate for one field; py < 0:
// of the column of owners at px (the area-weighted mean over all y).
double energy_ratio_at(const EnergyCase& ec, double nu, const std::string& extra, double px,
                       double py);

// Energy ratio W_pd / W_ccm at the centre of a 21x21 plate for one field.
double energy_ratio(const EnergyCase& ec, double nu,
                    const std::string& extra = "model: {formulation: seed}\n") {
  return energy_ratio_at(ec, nu, extra, 0.5, 0.5);
}

double energy_ratio_at(const EnergyCase& ec, double nu, const std::string& extra, double px,
                       double py) {
  const double E = 200e9, h = 0.05;
  auto b = build(plate_yaml(21, 1.0, h, nu, extra));
  // u = exx x + gxy/2 y, v = gxy/2 x + eyy y;  ry = kx x + kxy/2 y, rx = −(ky y + kxy/2 x)
  // so that κx = ∂ry/∂x, κy = −∂rx/∂y, κxy = ∂ry/∂y − ∂rx/∂x; w gives γxz, γyz with r = 0.
  auto q = field(b.model, [&](const Vec3& x, double* d) {
    d[0] = ec.exx * x[0] + 0.5 * ec.gxy * x[1];
    d[1] = 0.5 * ec.gxy * x[0] + ec.eyy * x[1];
    // w makes the Mindlin shear γ = ∇w + (ry, −rx) equal (gxz, gyz) (zero in pure bending).
    d[2] = ec.gxz * x[0] + ec.gyz * x[1] - 0.5 * ec.kx * x[0] * x[0] - 0.5 * ec.ky * x[1] * x[1] -
           0.5 * ec.kxy * x[0] * x[1];
    d[3] = -(ec.ky * x[1] + 0.5 * ec.kxy * x[0]);
    d[4] = ec.kx * x[0] + 0.5 * ec.kxy * x[1];
    d[5] = 0.0;
  });
  // A rigid-free drilling rotation consistent with the in-plane field: ½(v,x − u,y) = 0 here.
  const double D = E * h * h * h / (12 * (1 - nu * nu));
  const double Wm = E * h / (2 * (1 - nu * nu)) *
                    (ec.exx * ec.exx + ec.eyy * ec.eyy + 2 * nu * ec.exx * ec.eyy +
                     0.5 * (1 - nu) * ec.gxy * ec.gxy);
  const double Wb = 0.5 * D *
                    (ec.kx * ec.kx + ec.ky * ec.ky + 2 * nu * ec.kx * ec.ky +
                     0.5 * (1 - nu) * ec.kxy * ec.kxy);
  const double G = E / (2 * (1 + nu));
  const double Ws = 0.5 * (5.0 / 6.0) * G * h * (ec.gxz * ec.gxz + ec.gyz * ec.gyz);
  const double W_ccm = Wm + Wb + Ws;
  const auto W = b.model.energy_density(q.data());
  if (py < 0) {  // py < 0: the mean over the column of material points at px (all y)
    const PointCloud& cl = b.model.cloud();
    const double x0 = cl.x[nearest(b.model, px, 0.5)][0];
    double s = 0, a = 0;
    for (Index p = 0; p < cl.n_points(); ++p) {
      if (cl.fictitious[p] || std::abs(cl.x[p][0] - x0) > 1e-9) continue;
      const Index k = cl.owner_offset[p];
      s += W[k] * cl.owner_area[k], a += cl.owner_area[k];
    }
    return s / a / W_ccm;
  }
  const Index k = b.model.cloud().owner_offset[nearest(b.model, px, py)];
  return W[k] / W_ccm;
}

// The surface correction gives the free edge the classical energy of a homogeneous deformation,
// as the lattice correction does inside: every material family's own (directed) weights have the
// interior's moments, and the one weight per bond the kernels use is the mean of its two ends',
// which moves energy between the owners of a bond but keeps the sum. So the energy of a column of
// owners across the plate (x = 0.5, both free edges, y = 0 … 1) is the classical one. In-plane
// shear and twist (θ = θb = 0; k0 = 0: no drilling energy from the shear's bond rotation).
// Without the correction the column misses the truncated families' share.
TEST(SurfaceCorrection, FreeEdgeColumnHasTheClassicalEnergy) {
  const std::string sc = "model: {formulation: seed, k0: 0, lattice_correction: true, surface_correction: true}\n";
  const std::string lc = "model: {formulation: seed, k0: 0, lattice_correction: true}\n";
  for (const EnergyCase& ec : {EnergyCase{"shear", 0, 0, 2e-3, 0, 0, 0, 0, 0},
                               EnergyCase{"twist", 0, 0, 0, 0, 0, 4e-2, 0, 0}}) {
    const double column = energy_ratio_at(ec, 0.3, sc, 0.5, -1.0);
    const double inside = energy_ratio_at(ec, 0.3, sc, 0.5, 0.5);
    const double uncorrected = energy_ratio_at(ec, 0.3, lc, 0.5, -1.0);
    EXPECT_NEAR(column, 1.0, 1e-9) << ec.name;
    EXPECT_NEAR(inside, 1.0, 1e-9) << ec.name;
    EXPECT_LT(uncorrected, 0.95) << ec.name;  // 0.92 on this plate
    std::printf("[ surface  ] %s: column %.10f, inside %.10f, edge owner %.4f; lattice correction "
                "alone: column %.4f\n", ec.name, column, inside, energy_ratio_at(ec, 0.3, sc, 0.5, 0.0),
                uncorrected);
  }
}

// shear_stabilization α scales the transverse shear energy by h²/(h² + α δ²) (pure transverse
// shear, lattice-corrected interior owner: exact otherwise).
TEST(ShearStabilization, ScalesTheShearEnergy) {
  const EnergyCase ec{"gxz", 0, 0, 0, 0, 0, 0, 1e-3, 0};
  const double h = 0.05, delta = 3.015 / 21.0, alpha = 1.0;
  const double r = energy_ratio(ec, 0.3, "model: {formulation: seed, lattice_correction: true, shear_stabilization: 1.0}\n");
  EXPECT_NEAR(r, h * h / (h * h + alpha * delta * delta), 1e-3);
}

// drilling_factor is a dimensionless kT: a uniform drilling rotation rz (no in-plane motion)
// carries W = G h kT rz², independent of the thickness (the seed's kT = k0 h²/6 is in m²).
TEST(Drilling, DimensionlessFactorIsAShearModulusPenalty) {
  const double E = 200e9, nu = 0.3, h = 0.05, kT = 0.5, rz = 1e-3;
  auto b = build(plate_yaml(21, 1.0, h, nu, "model: {lattice_correction: true, drilling_factor: 0.5}\n"));
  std::vector<double> q(b.model.n_dofs(), 0.0);
  for (Index p = 0; p < b.model.n_points(); ++p) q[6 * p + 5] = rz;
  const auto W = b.model.energy_density(q.data());
  const Index k = b.model.cloud().owner_offset[nearest(b.model, 0.5, 0.5)];
  const double G = E / (2 * (1 + nu));
  EXPECT_NEAR(W[k] / (G * h * kT * rz * rz), 1.0, 1e-3);
}

class HomogeneousEnergy : public ::testing::TestWithParam<EnergyCase> {};

// (a) PD energy density at an interior point equals the classical one within 3% (docs/model.md §3),
// for the seed's §7.1 material (ν = 0.45), with the fields aligned with the lattice.
TEST_P(HomogeneousEnergy, MatchesClassicalWithinThreePercent) {
  const EnergyCase ec = GetParam();
  const double r45 = energy_ratio(ec, 0.45);
  EXPECT_NEAR(r45, 1.0, 0.03) << ec.name << ": W_pd / W_ccm = " << r45 << " (nu 0.45)";
  std::printf("[ energy   ] %-20s nu=0.45 %.4f  nu=0.3 %.4f  nu=0 %.4f\n", ec.name, r45,
              energy_ratio(ec, 0.3), energy_ratio(ec, 0.0));
}

// With the lattice correction the classical energy is reproduced for every homogeneous field and
// every ν (the fourth-harmonic cancellation makes the lattice sums isotropic).
class HomogeneousEnergyCorrected : public ::testing::TestWithParam<EnergyCase> {};

TEST_P(HomogeneousEnergyCorrected, LatticeCorrectionIsExactForAnyPoisson) {
  const EnergyCase ec = GetParam();
  const std::string corr = "model: {formulation: seed, lattice_correction: true}\n";
  for (double nu : {0.45, 0.3, 0.0}) {
    const double r = energy_ratio(ec, nu, corr);
    EXPECT_NEAR(r, 1.0, 0.005) << ec.name << " nu " << nu;
  }
  std::printf("[ energy   ] %-20s corrected: nu=0.45 %.4f  nu=0.3 %.4f  nu=0 %.4f\n", ec.name,
              energy_ratio(ec, 0.45, corr), energy_ratio(ec, 0.3, corr), energy_ratio(ec, 0.0, corr));
}

// The default (corrected) formulation at an interior point: the classical energy for every
// homogeneous membrane and bending field and every ν, the variational drilling term included
// (rz = the material rotation; its bonds' deviatoric λ is paid for by b (1 − kT/4) and a1);
// transverse shear is the stabilised h²/(h² + 0.5 δ²) of the classical one with ks = 1 (the
// reference energy uses 5/6).
class HomogeneousEnergyDefault : public ::testing::TestWithParam<EnergyCase> {};

TEST_P(HomogeneousEnergyDefault, ClassicalAtInteriorPoints) {
  const EnergyCase ec = GetParam();
  const double h = 0.05, delta = 3.015 / 21.0;
  const bool shear = ec.gxz != 0.0 || ec.gyz != 0.0;
  const double expected = shear ? 1.2 * h * h / (h * h + 0.5 * delta * delta) : 1.0;
  for (double nu : {0.45, 0.3, 0.0}) {
    const double r = energy_ratio(ec, nu, "model: {}\n");
    EXPECT_NEAR(r / expected, 1.0, 1e-3) << ec.name << " nu " << nu;
  }
}

// The square lattice at m = 3.015 is anisotropic in the deviatoric energy: its fourth bond
// moments are Σ ξ c⁴ = 1.037 and Σ ξ c²s² = 0.990 of the isotropic integrals (hand sums over
// the 28 neighbours), so pure shear with principal axes along the lattice (45° to γxy) carries
// 2·1.037·3/4 − 2·0.990/4 ... = 1.0607 of the classical energy. The kernel must reproduce that
// lattice value exactly (docs/verification.md discusses the anisotropy).
TEST(HomogeneousEnergyLattice, FortyFiveDegreeShearMatchesLatticeMoments) {
  double S4 = 0, S22 = 0;
  const double m = 3.015;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) {
      const double r = std::hypot(i, j);
      if (r == 0 || r > m) continue;
      const double c = i / r, s = j / r;
      S4 += r * c * c * c * c;
      S22 += r * c * c * s * s;
    }
  const double pi = 3.14159265358979323846;
  // e = ε (c² − s²): Σ ξ e² = ε² (2 S4 − 2 S22); isotropic integral ε² π m³ / 3 (per Δx³ units).
  const double expected = (2 * S4 - 2 * S22) / (pi * m * m * m / 3.0);
  // k0 = 0: this field has an in-plane bond rotation λ that the drilling penalty would also see.
  const double ratio =
      energy_ratio(EnergyCase{"shear45", 1e-3, -1e-3, 0, 0, 0, 0, 0, 0}, 0.3, "model: {formulation: seed, k0: 0}\n");
  EXPECT_NEAR(ratio, expected, 1e-9);
  EXPECT_NEAR(expected, 1.0607, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(
    Fields, HomogeneousEnergy,
    ::testing::Values(EnergyCase{"uniaxial", 1e-3, 0, 0, 0, 0, 0, 0, 0},
                      EnergyCase{"biaxial", 1e-3, 1e-3, 0, 0, 0, 0, 0, 0},
                      EnergyCase{"in-plane shear", 0, 0, 1e-3, 0, 0, 0, 0, 0},
                      EnergyCase{"cylindrical bending", 0, 0, 0, 1e-2, 0, 0, 0, 0},
                      EnergyCase{"spherical bending", 0, 0, 0, 1e-2, 1e-2, 0, 0, 0},
                      EnergyCase{"twist", 0, 0, 0, 0, 0, 1e-2, 0, 0},
                      EnergyCase{"transverse shear", 0, 0, 0, 0, 0, 0, 1e-3, 5e-4},
                      EnergyCase{"uniaxial at 45 deg", 5e-4, 5e-4, 1e-3, 0, 0, 0, 0, 0}),
    [](const auto& info) {
      std::string s = info.param.name;
      for (auto& ch : s)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return s;
    });

// Every homogeneous field of the corrected and default checks, and the test name of each.
const std::vector<EnergyCase> kAllFields = {
    {"uniaxial", 1e-3, 0, 0, 0, 0, 0, 0, 0},
    {"biaxial", 1e-3, 1e-3, 0, 0, 0, 0, 0, 0},
    {"in-plane shear", 0, 0, 1e-3, 0, 0, 0, 0, 0},
    {"cylindrical bending", 0, 0, 0, 1e-2, 0, 0, 0, 0},
    {"spherical bending", 0, 0, 0, 1e-2, 1e-2, 0, 0, 0},
    {"twist", 0, 0, 0, 0, 0, 1e-2, 0, 0},
    {"transverse shear", 0, 0, 0, 0, 0, 0, 1e-3, 5e-4},
    {"uniaxial at 45 deg", 5e-4, 5e-4, 1e-3, 0, 0, 0, 0, 0},
    {"shear at 45 deg", 1e-3, -1e-3, 0, 0, 0, 0, 0, 0}};

std::string field_name(const ::testing::TestParamInfo<EnergyCase>& info) {
  std::string s = info.param.name;
  for (auto& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Fields, HomogeneousEnergyDefault, ::testing::ValuesIn(kAllFields),
                         field_name);
INSTANTIATE_TEST_SUITE_P(Fields, HomogeneousEnergyCorrected, ::testing::ValuesIn(kAllFields),
                         field_name);

// With the dilatation correction too, the column across the plate has the classical energy of
// every homogeneous field, also the volumetric ones: each family's θ, θb are weighted (ν, its
// own, directed) to the interior's. At ν = 0 the dilatation term is a1 θ² = −W of biaxial stretch,
// so edge families whose θ is that of half a family add energy.
TEST(SurfaceCorrection, DilatationCorrectionGivesTheColumnTheClassicalEnergyOfEveryField) {
  const std::string dc =
      "model: {formulation: seed, k0: 0, lattice_correction: true, surface_correction: true, "
      "dilatation_correction: true}\n";
  const std::string sc =
      "model: {formulation: seed, k0: 0, lattice_correction: true, surface_correction: true}\n";
  for (double nu : {0.0, 0.3}) {
    for (const EnergyCase& ec : kAllFields) {
      if (ec.gxz != 0.0) continue;  // the reference's ks = 5/6 is not the seed's
      const double column = energy_ratio_at(ec, nu, dc, 0.5, -1.0);
      const double inside = energy_ratio_at(ec, nu, dc, 0.5, 0.5);
      EXPECT_NEAR(column, 1.0, 1e-9) << ec.name << " nu " << nu;
      EXPECT_NEAR(inside, 1.0, 1e-9) << ec.name << " nu " << nu;
      std::printf("[ surface  ] nu %.1f %-20s column %.10f (without the dilatation correction "
                  "%.4f), inside %.10f\n", nu, ec.name, column, energy_ratio_at(ec, nu, sc, 0.5, -1.0),
                  inside);
    }
  }
  EXPECT_GT(energy_ratio_at(kAllFields[1], 0.0, sc, 0.5, -1.0), 1.02);  // biaxial, ν = 0
}

TEST(Dilatation, HomogeneousAreaStrainAtInteriorPoint) {
  auto b = build(plate_yaml(21, 1.0, 0.05, 0.3, "model: {formulation: seed}\n"));
  auto q = field(b.model, [](const Vec3& x, double* d) {
    d[0] = 1e-3 * x[0];
    d[1] = 2e-3 * x[1];
    d[2] = d[3] = d[4] = d[5] = 0;
  });
  std::vector<double> th(b.model.cloud().n_owners()), thb(th.size());
  b.model.dilatations(q.data(), th.data(), thb.data());
  const Index k = b.model.cloud().owner_offset[nearest(b.model, 0.5, 0.5)];
  // Lattice sums without volume correction: θ ≈ 0.98 (εx + εy) per docs/model.md §3.
  EXPECT_NEAR(th[k] / 3e-3, 0.98, 0.02);
}

// A small irregular model: jittered positions, tilted normals, random thickness and ΔT.
// variational: the corrected formulation's variational drilling (drilling_factor 1, not k0).
// surface: also the surface correction with the dilatation correction.
Built random_model(double k0, bool corrected = false, bool coupled = false,
                   bool variational = false, bool surface = false, bool shear = false) {
  const std::string drilling = variational ? "drilling_factor: 1, drilling_variational: true"
                                           : "k0: " + std::to_string(k0);
  std::string yaml = plate_yaml(6, 0.6, 0.04, 0.27,
                                "model: {formulation: seed, " + drilling + ", lattice_correction: " +
                                    (corrected ? "true" : "false") + ", curvature_coupling: " +
                                    (coupled ? "true" : "false") +
                                    (surface ? ", surface_correction: true, "
                                               "dilatation_correction: true"
                                             : "") +
                                    (shear ? ", shear_correction: true" : "") + "}\n",
                                "[]", 1.2e-5);
  Case c = read_case_text(yaml, "random.yaml");
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (Index p = 0; p < c.cloud.n_points(); ++p) {
    c.cloud.x[p] += Vec3(0.02 * U(rng), 0.02 * U(rng), 0.01 * U(rng));
    c.cloud.temperature[p] = 30.0 * U(rng);
  }
  for (Index o = 0; o < c.cloud.n_owners(); ++o) {
    c.cloud.owner_thickness[o] *= 1.0 + 0.3 * U(rng);
    c.cloud.owner_area[o] *= 1.0 + 0.2 * U(rng);
    c.cloud.owner_normal[o] = Vec3(0.1 * U(rng), 0.1 * U(rng), 1.0).normalized();
  }
  ShellModel model(c.cloud, c.model);
  return Built{std::move(c), std::move(model)};
}

// (b) f = −∂U/∂q by central differences (exact for a quadratic U up to round-off).
TEST(Forces, AreMinusEnergyGradient) {
  // variant 3: the curvature coupling (the tilted normals give every bond a k_n); variant 4:
  // also the variational drilling term (every row then, u included); variant 5: also the
  // surface correction with its dilatation weights; variant 6: also the shear correction (its
  // forces through every owner's curvature fit)
  for (int variant = 0; variant < 7; ++variant) {
    const double k0 = variant == 0 ? 0.0 : 1.0;
    const bool variational = variant >= 4;
    auto b = random_model(k0, variant >= 2, variant >= 3, variational, variant >= 5, variant == 6);
    const auto& m = b.model;
    if (variant == 3) ASSERT_FALSE(m.bond_curvature().empty());
    if (variant >= 5) {
      ASSERT_FALSE(m.bonds().dil_weight.empty());
      ASSERT_TRUE(std::any_of(m.bonds().dil_weight.begin(), m.bonds().dil_weight.end(),
                              [](double v) { return std::abs(v - 1.0) > 1e-3; }));
    }
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    std::vector<double> q(m.n_dofs());
    for (auto& v : q) v = 1e-3 * U(rng);
    std::vector<double> f(m.n_dofs());
    m.internal_forces(q.data(), f.data());
    double fmax = 0.0;
    for (double v : f) fmax = std::max(fmax, std::abs(v));
    double err_max = 0.0;
    for (std::int64_t i = 0; i < m.n_dofs(); ++i) {
      // With drilling on, the u rows drop the drilling reaction by design: check rotations only.
      if (k0 > 0.0 && !variational && i % 6 < 3) continue;
      const double step = 1e-4;
      auto qp = q, qm = q;
      qp[i] += step;
      qm[i] -= step;
      const double g = (m.strain_energy(qp.data()) - m.strain_energy(qm.data())) / (2 * step);
      err_max = std::max(err_max, std::abs(f[i] + g));
    }
    EXPECT_LT(err_max / fmax, 1e-6) << "variant " << variant;
    if (variant == 6) {  // the correction is there to check: it changes the energy
      auto b5 = random_model(k0, true, true, true, true, false);
      const double U6 = m.strain_energy(q.data()), U5 = b5.model.strain_energy(q.data());
      EXPECT_GT(std::abs(U6 - U5), 1e-5 * std::abs(U5));
    }
  }
}

// Σ forces = 0 and the kernel is the serial-equivalent of itself: checked via momentum balance.
TEST(Forces, SumToZeroWithoutThermal) {
  auto b = random_model(1.0);
  auto& m = b.model;
  std::fill(m.cloud().temperature.begin(), m.cloud().temperature.end(), 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> q(m.n_dofs()), f(m.n_dofs());
  for (auto& v : q) v = 1e-3 * U(rng);
  m.internal_forces(q.data(), f.data());
  Vec3 sum = Vec3::Zero();
  double scale = 0.0;
  for (Index p = 0; p < m.n_points(); ++p)
    for (int a = 0; a < 3; ++a) sum[a] += f[6 * p + a], scale += std::abs(f[6 * p + a]);
  EXPECT_LT(sum.norm() / scale, 1e-12);
}

// (c) Rigid translations and infinitesimal rigid rotations of a free plate: zero forces.
TEST(Forces, RigidBodyMotionIsForceFree) {
  auto b = build(plate_yaml(12, 1.0, 0.05, 0.3));
  const auto& m = b.model;
  // Force scale: a unit... 1e-3 uniaxial strain field.
  auto qs = field(m, [](const Vec3& x, double* d) {
    d[0] = 1e-3 * x[0];
    d[1] = d[2] = d[3] = d[4] = d[5] = 0;
  });
  std::vector<double> f(m.n_dofs());
  m.internal_forces(qs.data(), f.data());
  double fscale = 0;
  for (double v : f) fscale = std::max(fscale, std::abs(v));
  const Vec3 c(0.3, -0.2, 0.1), w(1e-3, -2e-3, 1.5e-3);
  auto qr = field(m, [&](const Vec3& x, double* d) {
    const Vec3 u = c * 1e-3 + w.cross(x);
    for (int a = 0; a < 3; ++a) d[a] = u[a], d[3 + a] = w[a];
  });
  m.internal_forces(qr.data(), f.data());
  double fr = 0;
  for (double v : f) fr = std::max(fr, std::abs(v));
  EXPECT_LT(fr / fscale, 1e-11) << "rigid-motion force / strain force";
}

// (d) A free plate under uniform ΔT expands by αΔT with zero residual.
TEST(Thermal, FreePlateExpandsStressFree) {
  const double alpha = 1.2e-5, dT = 50.0;
  // Constraints consistent with the exact solution and removing every rigid motion: the centre
  // point fixed, uy of a point on the same row, and the out-of-plane DOFs (zero for a flat plate).
  auto b = build(plate_yaml(16, 1.0, 0.05, 0.3,
                            "temperature: 50\nconstraints:\n"
                            "  - {at: [0.5, 0.5, 0], dofs: all}\n"
                            "  - {at: [0.9, 0.5, 0], dofs: [uy]}\n"
                            "  - {set: all, dofs: [uz, rx, ry]}\n",
                            "[]", alpha));
  // The exact solution is εx = εy = αΔT about the fixed point; check the forces vanish there...
  const Index c = nearest(b.model, 0.5, 0.5);
  const Vec3 xc = b.model.cloud().x[c];
  auto qe = field(b.model, [&](const Vec3& x, double* d) {
    for (int a = 0; a < 3; ++a) d[a] = alpha * dT * (x[a] - xc[a]), d[3 + a] = 0;
  });
  std::vector<double> f(b.model.n_dofs()), f0(b.model.n_dofs()), zero(b.model.n_dofs(), 0.0);
  b.model.internal_forces(zero.data(), f0.data());
  b.model.internal_forces(qe.data(), f.data());
  EXPECT_LT(b.problem().norm_free(f.data()) / b.problem().norm_free(f0.data()), 1e-12);
  // ...and the implicit solver finds it.
  SolverSettings s;
  s.progress_interval_s = 0;
  s.tolerance = 1e-10;
  const SolveResult r = solve_implicit(b.problem(), s, nullptr);
  double err = 0, ref = 0;
  for (std::int64_t i = 0; i < b.model.n_dofs(); ++i)
    err = std::max(err, std::abs(r.q[i] - qe[i])), ref = std::max(ref, std::abs(qe[i]));
  EXPECT_LT(err / ref, 1e-5);  // solver accuracy: residual 1e-10, condition ~1e4
  EXPECT_LT(r.residual, 1e-10);
}

// (e) rz = ½(v,x − u,y) gives no drilling moment at an interior point, for a general in-plane
// gradient (stretch + shear + rotation), while a mismatched rz does.
TEST(Drilling, ConsistentRotationGivesNoMoment) {
  auto b = build(plate_yaml(21, 1.0, 0.05, 0.3));
  const double G11 = 1e-3, G12 = 4e-4, G21 = -7e-4, G22 = 2e-4;  // u_i,j
  auto make = [&](double extra_rz) {
    return field(b.model, [&](const Vec3& x, double* d) {
      d[0] = G11 * x[0] + G12 * x[1];
      d[1] = G21 * x[0] + G22 * x[1];
      d[2] = d[3] = d[4] = 0;
      d[5] = 0.5 * (G21 - G12) + extra_rz;
    });
  };
  const Index P = nearest(b.model, 0.5, 0.5);
  std::vector<double> f(b.model.n_dofs());
  auto q = make(1e-4);
  b.model.internal_forces(q.data(), f.data());
  const double m_wrong = std::abs(f[6 * P + 5]);
  q = make(0.0);
  b.model.internal_forces(q.data(), f.data());
  const double m_right = std::abs(f[6 * P + 5]);
  EXPECT_GT(m_wrong, 0.0);
  EXPECT_LT(m_right / m_wrong, 1e-10);
}

// The assembled bond stiffness equals the kernel's Jacobian when the dilatation terms vanish
// (ν = 1/3 makes a1 = ab = 0), including the unsymmetric drilling rows (the seed's formulation).
TEST(Stiffness, AssembledMatchesKernelJacobian) {
  auto b = build(plate_yaml(7, 0.7, 0.05, 1.0 / 3.0, "model: {formulation: seed}\n", "[left]"));
  const auto& m = b.model;
  EXPECT_LT(test::kernel_jacobian_error(m), 1e-12);
  std::vector<std::int64_t> map(m.n_dofs());
  for (std::int64_t i = 0; i < m.n_dofs(); ++i) map[i] = i;
  const double scale =
      Eigen::MatrixXd(assemble_bond_stiffness(m, map, m.n_dofs(), false)).cwiseAbs().maxCoeff();
  // And the symmetric-drilling variant is symmetric.
  SparseMatrix Ks = assemble_bond_stiffness(m, map, m.n_dofs(), true);
  Eigen::MatrixXd Ksd = Eigen::MatrixXd(Ks);
  EXPECT_LT((Ksd - Ksd.transpose()).cwiseAbs().maxCoeff() / scale, 1e-14);
}

// The corrected formulation's variational drilling term (here drilling_factor 1): K is the kernel's
// Jacobian and symmetric. Its a1 = a1_seed + kT E h / (8 (1 + ν)) vanishes at ν = (2 − kT) /
// (6 − kT) = 0.2, where the translation rows are exact; ν = 1/3 (ab = 0) checks the rotations'.
TEST(Stiffness, VariationalDrillingMatchesKernelJacobian) {
  for (const auto& [nu, rows] : {std::pair{0.2, test::Rows::translations},
                                 std::pair{1.0 / 3.0, test::Rows::rotations}}) {
    auto b = build(plate_yaml(7, 0.7, 0.05, nu, "model: {drilling_factor: 1}\n", "[left]"));
    const auto& m = b.model;
    ASSERT_TRUE(m.options().drilling_variational);
    EXPECT_LT(test::kernel_jacobian_error(m, rows), 1e-12) << "nu " << nu;
    if (rows == test::Rows::translations) EXPECT_NEAR(m.constants().a1[0], 0.0, 1e-6 * m.constants().A_b[0]);
    std::vector<std::int64_t> map(m.n_dofs());
    for (std::int64_t i = 0; i < m.n_dofs(); ++i) map[i] = i;
    const Eigen::MatrixXd K = Eigen::MatrixXd(assemble_bond_stiffness(m, map, m.n_dofs(), false));
    EXPECT_LT((K - K.transpose()).cwiseAbs().maxCoeff() / K.cwiseAbs().maxCoeff(), 1e-14);
  }
}

// The force kernel gives bitwise the same result with 1 and 2 threads (each point's loop writes
// only its own entries and sums its bonds in a fixed order).
TEST(Forces, IndependentOfThreadCount) {
  auto b = random_model(1.0);
  std::vector<double> q(b.model.n_dofs()), f1(q.size()), f2(q.size());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (auto& v : q) v = 1e-3 * U(rng);
  omp_set_num_threads(1);
  b.model.internal_forces(q.data(), f1.data());
  omp_set_num_threads(2);
  b.model.internal_forces(q.data(), f2.data());
  EXPECT_EQ(f1, f2);
}

// max |a − b| / max |b| (and max |b| > 0).
double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double err = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    err = std::max(err, std::abs(a[i] - b[i])), scale = std::max(scale, std::abs(b[i]));
  EXPECT_GT(scale, 0.0);
  return err / scale;
}

// The plate the kernel-path tests compare on (thermal: α = 1.2e-5, one clamped edge).
// The seed formulation: one coefficient set for every owner (no surface correction), so every
// fast path applies.
std::string kernel_path_plate() {
  return plate_yaml(11, 1.0, 0.05, 0.3, "model: {formulation: seed}\n", "[left]", 1.2e-5);
}

// The case built with a kernel fast path switched off (ModelOptions::kernel_paths).
Built build_without(const std::string& yaml, bool ModelOptions::KernelPaths::*path) {
  Case c = read_case_text(yaml, "test.yaml");
  c.model.kernel_paths.*path = false;
  ShellModel model(c.cloud, c.model);
  return Built{std::move(c), std::move(model)};
}

// A flat model takes the kernel's fast path (bond frames from the positions: t, n and ξ are not
// streamed; force_kernel.hpp), which gives the stored frames' forces to round-off, heated and
// with broken bonds too. A curved model is never flat (Curved.* tests).
TEST(Forces, FlatFramesFromPositionsMatchStoredFrames) {
  const std::string yaml = kernel_path_plate();
  auto fast = build(yaml);
  auto stored = build_without(yaml, &ModelOptions::KernelPaths::flat);
  ASSERT_TRUE(fast.model.flat_frames());
  ASSERT_TRUE(fast.model.planar());
  ASSERT_FALSE(stored.model.flat_frames());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> q(fast.model.n_dofs()), f1(q.size()), f2(q.size());
  for (auto& v : q) v = 1e-3 * U(rng);
  for (BondIndex i = 0; i < fast.model.bonds().n_bonds(); i += 7)
    fast.model.bonds().intact[i] = stored.model.bonds().intact[i] = 0;
  for (bool heated : {false, true}) {
    if (heated)
      for (Index p = 0; p < fast.model.n_points(); ++p)
        fast.model.cloud().temperature[p] = stored.model.cloud().temperature[p] = 40.0 * U(rng);
    fast.model.internal_forces(q.data(), f1.data());
    stored.model.internal_forces(q.data(), f2.data());
    EXPECT_LT(max_relative_difference(f1, f2), 1e-13) << (heated ? "heated" : "unheated");
  }
}

// The same heated plate turned out of the xy-plane: flat but not planar, so the kernel takes
// its general flat path (frames from the positions, all components). With q turned alike, the
// forces and moments are the planar model's, turned: to round-off.
TEST(Forces, TurnedFlatPlateGivesTurnedForces) {
  auto b = build(plate_yaml(13, 1.0, 0.05, 0.3, "", "[left]", 1.2e-5));
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(0.3, Vec3::UnitX()))
          .toRotationMatrix();
  Case c = b.c;
  for (auto& x : c.cloud.x) x = R * x + Vec3(0.1, -0.2, 0.3);
  for (auto& n : c.cloud.owner_normal) n = R * n;
  for (auto& t : c.cloud.owner_tangent) t = R * t;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (Index p = 0; p < c.cloud.n_points(); ++p)
    b.model.cloud().temperature[p] = c.cloud.temperature[p] = 40.0 * U(rng);
  ShellModel turned(c.cloud, c.model);
  ASSERT_TRUE(b.model.planar());
  ASSERT_TRUE(turned.flat_frames());
  ASSERT_FALSE(turned.planar());
  std::vector<double> q(b.model.n_dofs()), qt(q.size()), f(q.size()), ft(q.size()), fb(q.size());
  for (auto& v : q) v = 1e-3 * U(rng);
  // out = R in, for each point's translation and rotation 3-vectors.
  auto turn = [](const Eigen::Matrix3d& R, const std::vector<double>& in,
                 std::vector<double>& out) {
    for (std::size_t i = 0; i < in.size(); i += 3) {
      Eigen::Map<Vec3> dst(&out[i]);
      dst = R * Vec3(&in[i]);
    }
  };
  turn(R, q, qt);
  b.model.internal_forces(q.data(), f.data());
  turned.internal_forces(qt.data(), ft.data());
  turn(R.transpose(), ft, fb);
  EXPECT_LT(max_relative_difference(fb, f), 1e-12);
}

// The same random temperatures (±40 K) on the two builds of one case, and the internal forces
// of both at the same random q.
template <class Built>
std::pair<std::vector<double>, std::vector<double>> heated_forces_of_both(Built& a, Built& b,
                                                                          unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (Index p = 0; p < a.model.n_points(); ++p)
    a.model.cloud().temperature[p] = b.model.cloud().temperature[p] = 40.0 * U(rng);
  std::vector<double> q(a.model.n_dofs()), fa(q.size()), fb(q.size());
  for (auto& v : q) v = 1e-3 * U(rng);
  a.model.internal_forces(q.data(), fa.data());
  b.model.internal_forces(q.data(), fb.data());
  return {fa, fb};
}

// One material and thickness: the kernel takes every owner's θ-independent coefficients from
// one per-area value instead of gathering them (force_kernel.hpp Args::uniform_coef), which
// gives the gathered coefficients' forces to round-off (kernel_paths.uniform = false: gathered).
TEST(Forces, UniformCoefficientsMatchGatheredOnes) {
  const std::string yaml = kernel_path_plate();
  auto fast = build(yaml);
  auto gathered = build_without(yaml, &ModelOptions::KernelPaths::uniform);
  ASSERT_TRUE(fast.model.uniform_coefficients());
  ASSERT_FALSE(gathered.model.uniform_coefficients());
  ASSERT_FALSE(random_model(1.0).model.uniform_coefficients());  // random thickness
  const auto [f1, f2] = heated_forces_of_both(fast, gathered, 9);
  EXPECT_LT(max_relative_difference(f1, f2), 1e-13);
}

// The default (corrected) formulation: mirrored clamp layers have no energy of their own (every
// coefficient 0), and the uniform path covers them through its bond weights ω (m_k + m_j)/2;
// the same forces as the gathered coefficients, on a flat plate and on a curved panel.
TEST(Forces, UniformCoefficientsWithMirroredLayersMatchGatheredOnes) {
  for (const std::string yaml :
       {plate_yaml(11, 1.0, 0.05, 0.3, "", "[left, bottom]", 1.2e-5),
        std::string("material: {E: 200.0e9, nu: 0.3, alpha: 1.2e-5}\nshell:\n  geometry: {type: "
                    "cylinder_panel, radius: 1.0, angle: [60, 110], length: 0.6, n_axial: 9, "
                    "n_hoop: 11}\n  thickness: 0.05\n  clamped: [angle_min]\n")}) {
    auto fast = build(yaml);
    auto gathered = build_without(yaml, &ModelOptions::KernelPaths::uniform);
    ASSERT_FALSE(fast.c.cloud.ghosts.empty());
    ASSERT_TRUE(fast.model.uniform_coefficients());
    ASSERT_FALSE(gathered.model.uniform_coefficients());
    const auto [f1, f2] = heated_forces_of_both(fast, gathered, 11);
    EXPECT_LT(max_relative_difference(f1, f2), 1e-13);
  }
}

// A built-in plate has exact tangents, so every owner's area is the same to the last bit, and
// the kernel uses that one value instead of gathering A_j (Args::one_area;
// kernel_paths.one_area = false: gathered). A value equal to the gathered ones gives the same bits.
// A cylinder panel's areas scatter (finite-difference tangents): it gathers them.
TEST(Forces, OneAreaGivesTheGatheredBits) {
  const std::string yaml = kernel_path_plate();
  auto fast = build(yaml);
  auto gathered = build_without(yaml, &ModelOptions::KernelPaths::one_area);
  ASSERT_TRUE(fast.model.one_area());
  ASSERT_TRUE(fast.model.planar());
  ASSERT_FALSE(gathered.model.one_area());
  ASSERT_FALSE(build("material: {E: 200.0e9, nu: 0.3}\nshell:\n  geometry: {type: cylinder_panel, "
                     "radius: 1.0, angle: [0, 60], length: 1.0, n_axial: 8, n_hoop: 8}\n"
                     "  thickness: 0.05\n")
                   .model.one_area());  // finite-difference tangents
  const auto [f1, f2] = heated_forces_of_both(fast, gathered, 11);
  EXPECT_EQ(f1, f2);  // exact comparison of doubles: bitwise equality
}

// The corrected formulation's ω and k_n, rounded to 32 significant bits, are the same bit for
// bit in families equal up to round-off (a lattice's interior, congruent families on a
// cylinder): the SIMD kernels read one shared slice per class instead of one value per bond
// (Args::family_weight; kernel_paths.shared = false: the per-bond arrays), with the same bits.
// Plate (ω, planar path, mirrored layers' ω (m_k + m_j)/2) and curved panel (ω and k_n, stored
// frames).
// The kernel passes are looked up for the model's own paths (kernel::kernels_for, once when
// it is built): a single planar plate of one area and material takes every fast path, the
// owner-as-point one included; a path switched off in ModelOptions::kernel_paths is not taken.
TEST(Forces, KernelPathsAreTheModelsOwn) {
  const std::string yaml = kernel_path_plate();
  auto fast = build(yaml);
  const kernel::Paths& p = fast.model.kernel_paths();
  EXPECT_EQ(p.frames, kernel::Frames::planar);
  EXPECT_TRUE(p.one_owner_per_point);
  EXPECT_TRUE(p.uniform_coef);
  EXPECT_TRUE(p.one_area);
  EXPECT_EQ(p.unit_weight, fast.model.unit_weights());
  auto slow = build_without(yaml, &ModelOptions::KernelPaths::flat);
  EXPECT_EQ(slow.model.kernel_paths().frames, kernel::Frames::stored);
  auto gathered = build_without(yaml, &ModelOptions::KernelPaths::uniform);
  EXPECT_FALSE(gathered.model.kernel_paths().uniform_coef);
  EXPECT_TRUE(gathered.model.kernel_paths().one_owner_per_point);
}

// The kernel_isa_* runs: the instruction set asked for through the test runner's environment
// hook (tests/main.cpp) is the one the kernels run with (avx2 falls back to the scalar kernel on
// a CPU without it). The default run has nothing to check.
TEST(Forces, RequestedInstructionSetIsUsed) {
  const char* want = std::getenv("PDSHELL_KERNEL_ISA");
  if (!want) GTEST_SKIP() << "PDSHELL_KERNEL_ISA is not set";
  const std::string isa = kernel::isa(), asked = want;
  if (asked == "baseline") EXPECT_EQ(isa, "baseline");
#if defined(__x86_64__) && defined(__GNUC__)
  if (asked == "avx2") {
    __builtin_cpu_init();
    const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    EXPECT_EQ(isa, has ? "avx2" : "baseline");
  }
#endif
  std::printf("[ isa      ] asked %s, kernels run %s\n", want, isa.c_str());
}

TEST(Forces, SharedFamilyDataGiveThePerBondBits) {
  for (const std::string yaml :
       {plate_yaml(30, 1.0, 0.05, 0.3, "", "[left, bottom]", 1.2e-5),
        std::string("material: {E: 200.0e9, nu: 0.3, alpha: 1.2e-5}\nshell:\n  geometry: {type: "
                    "cylinder_panel, radius: 1.0, angle: [60, 110], length: 0.6, n_axial: 30, "
                    "n_hoop: 30}\n  thickness: 0.02\n  clamped: [angle_min]\n")}) {
    auto shared = build(yaml);
    auto per_bond = build_without(yaml, &ModelOptions::KernelPaths::shared);
    const double n_bonds = static_cast<double>(shared.model.bonds().n_bonds());
    ASSERT_GT(shared.model.weight_store_values(), 0u);
    // Measured 0.12 (plate), 0.19 and 0.22 (panel) at 30 × 30, where a fifth of the families
    // touch an edge; 0.003 and 0.03 at the benchmark's 200 × 200.
    EXPECT_LT(shared.model.weight_store_values(), 0.3 * n_bonds);
    const bool curved = !shared.model.bond_curvature().empty();
    EXPECT_EQ(curved, shared.model.curvature_store_values() > 0);
    EXPECT_LT(shared.model.curvature_store_values(), 0.3 * n_bonds);
    EXPECT_EQ(per_bond.model.weight_store_values() + per_bond.model.curvature_store_values(), 0u);
    for (double w : shared.model.bonds().weight) {  // 32 significant bits
      int e = 0;
      const double m = std::frexp(w, &e);
      EXPECT_EQ(std::ldexp(m, 32), std::nearbyint(std::ldexp(m, 32)));
    }
    const auto [f1, f2] = heated_forces_of_both(shared, per_bond, 13);
    EXPECT_EQ(f1, f2);  // exact comparison of doubles: bitwise equality
  }
}

}  // namespace
}  // namespace pdshell
