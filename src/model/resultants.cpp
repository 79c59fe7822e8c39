#include "model/resultants.hpp"

#include "model/bond_measures.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace pdshell {

Resultants compute_resultants(const ShellModel& model, const double* q,
                              const std::function<void(double*, int)>& exchange_halo) {
  const PointCloud& cl = model.cloud();
  const Bonds& b = model.bonds();
  constexpr int F = Resultants::kFields;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Resultants out;
  out.values.assign(std::size_t(F) * cl.n_points(), nan);
  // Pass 1: N, M and the face stresses from the membrane and bending fits; M also as a global
  // tensor (Σ M_ab a_a ⊗ a_b), which pass 2 reads in each point's frame.
  std::vector<Eigen::Matrix3d> Mg(cl.n_points(), Eigen::Matrix3d::Constant(nan));
#pragma omp parallel for schedule(dynamic, 256)
  for (Index p = 0; p < cl.n_points(); ++p) {
    const Index k = cl.owner_offset[p];  // the point's first owner
    const Vec3 n = cl.owner_normal[k], a1 = cl.owner_tangent[k], a2 = n.cross(a1);
    const Material& mat = cl.materials[cl.owner_material[k]];
    const double h = cl.owner_thickness[k];
    Eigen::Matrix3d A3 = Eigen::Matrix3d::Zero();
    Eigen::Vector3d be = Eigen::Vector3d::Zero(), bb = Eigen::Vector3d::Zero();
    for (BondIndex i = b.offset[k]; i < b.offset[k + 1]; ++i) {
      if (!b.intact[i]) continue;
      const Index jo = b.nbr[i], j = cl.owner_point[jo];
      const Vec3 t(&b.t[3 * i]);
      const double xi = b.xi[i];
      const BondMeasures bm = measure(q + 6 * p, q + 6 * j, &b.t[3 * i], &b.n[3 * i], xi);
      const double Tkj = 0.5 * (cl.temperature[p] + cl.temperature[j]);
      const double e = bm.e - mat.alpha * Tkj;
      const double eb = bm.eb;
      double c = t.dot(a1), s = t.dot(a2);
      const double len = std::hypot(c, s);
      c /= len, s /= len;
      const double w = xi * cl.owner_area[jo];
      const Eigen::Vector3d phi(c * c, s * s, 2 * c * s);
      A3 += w * phi * phi.transpose();
      be += w * e * phi;
      bb += w * eb * phi;
    }
    // The fit is determined when its normal matrix is well conditioned (three bond directions).
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A3, Eigen::EigenvaluesOnly);
    const double l_max = es.eigenvalues()(2);
    if (!(l_max > 0.0) || es.eigenvalues()(0) < 1e-8 * l_max) continue;
    const auto ldlt = A3.ldlt();
    const Eigen::Vector3d eps = ldlt.solve(be), kap = ldlt.solve(bb);
    const double E = mat.E, nu = mat.nu, Q0 = E / (1 - nu * nu), G = E / (2 * (1 + nu));
    // Plane stress on (ε11, ε22, 2 ε12): σ = C ε (ε12 the tensor shear strain).
    auto stress = [&](const Eigen::Vector3d& v) {
      return Eigen::Vector3d(Q0 * (v(0) + nu * v(1)), Q0 * (v(1) + nu * v(0)), 2 * G * v(2));
    };
    const Eigen::Vector3d sm = stress(eps), sb = stress(kap);
    auto mises = [](const Eigen::Vector3d& sg) {
      return std::sqrt(sg(0) * sg(0) - sg(0) * sg(1) + sg(1) * sg(1) + 3 * sg(2) * sg(2));
    };
    double* v = &out.values[std::size_t(F) * p];
    for (int a = 0; a < 3; ++a) v[a] = h * sm(a), v[3 + a] = h * h * h / 12.0 * sb(a);
    v[8] = mises(sm + 0.5 * h * sb);
    v[9] = mises(sm - 0.5 * h * sb);
    Mg[p] = v[3] * a1 * a1.transpose() + v[4] * a2 * a2.transpose() +
            v[5] * (a1 * a2.transpose() + a2 * a1.transpose());
  }
  if (exchange_halo) {  // the halo's M from its owners
    std::vector<double> flat(9 * std::size_t(cl.n_points()));
    for (Index p = 0; p < cl.n_points(); ++p)
      for (int e = 0; e < 9; ++e) flat[9 * std::size_t(p) + e] = Mg[p](e / 3, e % 3);
    exchange_halo(flat.data(), 9);
    for (Index p = 0; p < cl.n_points(); ++p)
      for (int e = 0; e < 9; ++e) Mg[p](e / 3, e % 3) = flat[9 * std::size_t(p) + e];
  }
  // Pass 2: Q_a = ∂M_ab/∂x_b, the least-squares gradient of the neighbours' M (read in this
  // point's frame) over the family: ΔM/ξ ≈ ∇M·t, weights ξ A_j.
#pragma omp parallel for schedule(dynamic, 256)
  for (Index p = 0; p < cl.n_points(); ++p) {
    double* v = &out.values[std::size_t(F) * p];
    if (std::isnan(v[3])) continue;
    const Index k = cl.owner_offset[p];
    const Vec3 n = cl.owner_normal[k], a1 = cl.owner_tangent[k], a2 = n.cross(a1);
    const Eigen::Matrix3d& Mk = Mg[p];
    Eigen::Matrix2d A2 = Eigen::Matrix2d::Zero();
    Eigen::Vector2d g11 = Eigen::Vector2d::Zero(), g22 = g11, g12 = g11;
    for (BondIndex i = b.offset[k]; i < b.offset[k + 1]; ++i) {
      if (!b.intact[i]) continue;
      const Index jo = b.nbr[i], j = cl.owner_point[jo];
      if (std::isnan(Mg[j](0, 0))) continue;
      const Vec3 dx = cl.x[j] - cl.x[p];
      const double xi = b.xi[i];
      const Eigen::Vector2d t(dx.dot(a1) / xi, dx.dot(a2) / xi);
      const Eigen::Matrix3d dM = (Mg[j] - Mk) / xi;
      const double w = xi * cl.owner_area[jo];
      A2 += w * t * t.transpose();
      g11 += w * a1.dot(dM * a1) * t;
      g22 += w * a2.dot(dM * a2) * t;
      g12 += w * a1.dot(dM * a2) * t;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(A2, Eigen::EigenvaluesOnly);
    if (!(es.eigenvalues()(1) > 0.0) || es.eigenvalues()(0) < 1e-8 * es.eigenvalues()(1)) continue;
    const auto ldlt = A2.ldlt();
    const Eigen::Vector2d d11 = ldlt.solve(g11), d22 = ldlt.solve(g22), d12 = ldlt.solve(g12);
    v[6] = d11(0) + d12(1);
    v[7] = d12(0) + d22(1);
  }
  return out;
}

}  // namespace pdshell
