// The transverse shear correction (ModelOptions::shear_correction, docs/model.md §3.4).
//
// A bond's shear γ = Δu·n/ξ + (r_k + r_j)·p/2 compares the chord slope with the mean of the
// end rotations ψ = r·p. For a Kirchhoff field (ψ = −w') that is cubic along the bond the two
// differ by −ξ² w'''/12 = (ξ/12)(ψ'_j − ψ'_k): a linearly varying moment then carries a shear
// energy ∝ G h ξ⁴ w'''², which locks thin shells when δ ≫ h. With ψ' at each end taken from the
// owner's curvature tensor K (e_b = Δr·p/ξ = t·Δ(r × n)/ξ: K is the symmetric gradient of r × n
// in the tangent plane),
//
//     γc = γ − (ξ/12) t·(K_j − K_k)·t
//
// vanishes for every cubic Kirchhoff field, is γ for a homogeneous transverse shear (K = 0), and
// changes sign with the bond (t → −t), like γ. The bond terms' shear energy (Cs/4) γ² becomes
// (Cs/4) γc².
//
// K_k is a least-squares fit over k's family of e_b,i ≈ B_i·x, x = (κ11, κ22, κ12, g1 … g4),
// B = (c², s², 2cs, (ξ/δ)(c³, c²s, cs², s³)) with (c, s) the bond direction in k's tangent frame
// (a1, a2 = n × a1): the chord's e_b is K at the bond's midpoint, and the odd terms take up
// K's gradient, so a truncated family (an edge) still gives K at its own point. Weights w_i =
// μ_i A_j; x = G⁻¹ Σ_i w_i e_b,i B_i, G = Σ_i w_i B_i B_iᵀ (a pseudo-inverse where the family
// has too few directions); K = κ11 a1 a1ᵀ + κ22 a2 a2ᵀ + κ12 (a1 a2ᵀ + a2 a1ᵀ).
//
// Forces: through γc's own dependence on u and r, as before; and through K_k, which depends on
// the rotations of k's family. With the pair energy P = ½ ω (S_k A_j + S_j A_k) ξ γc² (docs/
// model.md §4's S), ∂P/∂K_k = ws ξ (ξ/12) t tᵀ, ws = ω (S_k A_j + S_j A_k) γc, so ∂U/∂κ_k = σ_k
// = Σ_i ws_i ξ_i²/12 (c², s², 2cs), ∂U/∂e_b,i = w_i λ_k·B_i with λ_k = G⁻¹ (σ_k, 0), and the force
// on r_k of bond i is (A_j λ_k·B_i + A_k λ_j·B_ji) p/ξ (the second term from j's fit, through the
// reverse bond ji, whose t is −t).
//
// Three passes over the bonds (K; the direct forces and σ; the forces through K), each in
// parallel over owners with per-owner results, so results do not depend on the thread count.
#include <cmath>

#include <Eigen/Dense>

#include "model/bond_measures.hpp"
#include "model/shell_model.hpp"

namespace pdshell {

namespace {
constexpr int kFit = 7;  // unknowns of an owner's curvature fit

// t·M·t of a 3 × 3 matrix stored row by row.
inline double quad(const double* M, const double* t) {
  double s = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) s += t[a] * M[3 * a + b] * t[b];
  return s;
}

// The fit's basis of a bond with direction t (global), length ξ, in the frame (a1, a2); δ the
// owner's horizon.
inline void basis(const double* t, double xi, double delta, const Vec3& a1, const Vec3& a2,
                  double* B) {
  const double c = a1[0] * t[0] + a1[1] * t[1] + a1[2] * t[2];
  const double s = a2[0] * t[0] + a2[1] * t[1] + a2[2] * t[2];
  const double r = xi / delta;
  B[0] = c * c, B[1] = s * s, B[2] = 2.0 * c * s;
  B[3] = r * c * c * c, B[4] = r * c * c * s, B[5] = r * c * s * s, B[6] = r * s * s * s;
}
}  // namespace

void ShellModel::shear_curvatures(const double* q) const {
  const Index n_own = cloud_.n_owners();
  shear_K_.assign(9 * std::size_t(n_own), 0.0);
  if (shear_key_.size() != std::size_t(n_own)) {
    shear_key_.assign(n_own, ~std::uint64_t{0});
    shear_R_.assign(3 * kFit * std::size_t(n_own), 0.0);
  }
  const auto& op = cloud_.owner_point;
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < n_own; ++k) {
    const Vec3 n = cloud_.owner_normal[k], a1 = cloud_.owner_tangent[k], a2 = n.cross(a1);
    const double delta = cloud_.parts[cloud_.owner_part[k]].delta();
    // The fit's normal matrix changes only with the family's intact bonds.
    std::uint64_t key = 0;
    for (BondIndex i = bonds_.offset[k]; i < bonds_.offset[k + 1]; ++i)
      if (bonds_.intact[i]) key = key * 1000003u + std::uint64_t(i - bonds_.offset[k] + 1);
    double* R = &shear_R_[3 * kFit * std::size_t(k)];
    if (key != shear_key_[k]) {
      Eigen::Matrix<double, kFit, kFit> G = Eigen::Matrix<double, kFit, kFit>::Zero();
      for (BondIndex i = bonds_.offset[k]; i < bonds_.offset[k + 1]; ++i) {
        if (!bonds_.intact[i]) continue;
        Eigen::Matrix<double, kFit, 1> B;
        basis(&bonds_.t[3 * i], bonds_.xi[i], delta, a1, a2, B.data());
        G += cloud_.owner_area[bonds_.nbr[i]] * B * B.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kFit, kFit>> eig(G);
      const auto& ev = eig.eigenvalues();
      const double top = ev.maxCoeff();
      Eigen::Matrix<double, kFit, 1> inv;
      for (int a = 0; a < kFit; ++a) inv[a] = top > 0.0 && ev[a] > 1e-10 * top ? 1.0 / ev[a] : 0.0;
      const Eigen::Matrix<double, kFit, kFit> Gi =
          eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < kFit; ++b) R[kFit * a + b] = Gi(a, b);
      shear_key_[k] = key;
    }
    const double* qk = q + kDofsPerPoint * op[k];
    double r[kFit] = {};
    for (BondIndex i = bonds_.offset[k]; i < bonds_.offset[k + 1]; ++i) {
      if (!bonds_.intact[i]) continue;
      const Index j = bonds_.nbr[i];
      const double* t = &bonds_.t[3 * i];
      double p[3];
      cross3(&bonds_.n[3 * i], t, p);
      const double* qj = q + kDofsPerPoint * op[j];
      const double dr[3] = {qj[3] - qk[3], qj[4] - qk[4], qj[5] - qk[5]};
      const double web = cloud_.owner_area[j] * dot3(dr, p) * bonds_.inv_xi[i];
      double B[kFit];
      basis(t, bonds_.xi[i], delta, a1, a2, B);
      for (int x = 0; x < kFit; ++x) r[x] += web * B[x];
    }
    double kap[3] = {};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < kFit; ++b) kap[a] += R[kFit * a + b] * r[b];
    double* K = &shear_K_[9 * std::size_t(k)];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        K[3 * a + b] = kap[0] * a1[a] * a1[b] + kap[1] * a2[a] * a2[b] +
                       kap[2] * (a1[a] * a2[b] + a2[a] * a1[b]);
  }
}

double ShellModel::shear_correction(BondIndex i, Index k, Index j) const {
  const double* t = &bonds_.t[3 * i];
  return -bonds_.xi[i] / 12.0 *
         (quad(&shear_K_[9 * std::size_t(j)], t) - quad(&shear_K_[9 * std::size_t(k)], t));
}

void ShellModel::add_shear_correction_forces(const double* q, double* f) const {
  const Index n_own = cloud_.n_owners();
  shear_L_.assign(kFit * std::size_t(n_own), 0.0);
  shear_f_.assign(6 * std::size_t(n_own), 0.0);
  const auto& op = cloud_.owner_point;
  // Pass 2: the direct forces of γc − γ, and σ_k → λ_k = G⁻¹ (σ_k, 0).
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < n_own; ++k) {
    const Vec3 n = cloud_.owner_normal[k], a1 = cloud_.owner_tangent[k], a2 = n.cross(a1);
    const double* qk = q + kDofsPerPoint * op[k];
    const double Sk = coef_[k].s, Ak = coef_[k].area;
    double sig[3] = {}, fk[6] = {};
    for (BondIndex i = bonds_.offset[k]; i < bonds_.offset[k + 1]; ++i) {
      if (!bonds_.intact[i]) continue;
      const Index j = bonds_.nbr[i];
      const double* t = &bonds_.t[3 * i];
      const double* nb = &bonds_.n[3 * i];
      const double xi = bonds_.xi[i];
      const BondMeasures m = measure(qk, q + kDofsPerPoint * op[j], t, nb, xi);
      const double corr = shear_correction(i, k, j);
      const double cs = bonds_.weight[i] * (Sk * coef_[j].area + coef_[j].s * Ak);
      const double dws = cs * corr;
      for (int c = 0; c < 3; ++c) {
        fk[c] += dws * nb[c];
        fk[3 + c] -= 0.5 * xi * dws * m.p[c];
      }
      const double g = cs * (m.gamma + corr) * xi * xi / 12.0;
      const double c = a1[0] * t[0] + a1[1] * t[1] + a1[2] * t[2];
      const double s = a2[0] * t[0] + a2[1] * t[1] + a2[2] * t[2];
      sig[0] += g * c * c;
      sig[1] += g * s * s;
      sig[2] += g * 2.0 * c * s;
    }
    const double* R = &shear_R_[3 * kFit * std::size_t(k)];
    double* lam = &shear_L_[kFit * std::size_t(k)];
    for (int b = 0; b < kFit; ++b)
      lam[b] = R[b] * sig[0] + R[kFit + b] * sig[1] + R[2 * kFit + b] * sig[2];
    for (int c = 0; c < 6; ++c) shear_f_[6 * std::size_t(k) + c] = fk[c];
  }
  // Pass 3: the forces through K (k's fit and, by the reverse bond, j's), then per point.
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < n_own; ++k) {
    const Vec3 n = cloud_.owner_normal[k], a1 = cloud_.owner_tangent[k], a2 = n.cross(a1);
    const double dk = cloud_.parts[cloud_.owner_part[k]].delta();
    const double Ak = coef_[k].area;
    const double* lk = &shear_L_[kFit * std::size_t(k)];
    double fr[3] = {};
    for (BondIndex i = bonds_.offset[k]; i < bonds_.offset[k + 1]; ++i) {
      if (!bonds_.intact[i]) continue;
      const Index j = bonds_.nbr[i];
      const double* t = &bonds_.t[3 * i];
      const double xi = bonds_.xi[i];
      const Vec3 nj = cloud_.owner_normal[j], b1 = cloud_.owner_tangent[j], b2 = nj.cross(b1);
      const double mt[3] = {-t[0], -t[1], -t[2]};
      double Bk[kFit], Bj[kFit];
      basis(t, xi, dk, a1, a2, Bk);
      basis(mt, xi, cloud_.parts[cloud_.owner_part[j]].delta(), b1, b2, Bj);
      const double* lj = &shear_L_[kFit * std::size_t(j)];
      double own = 0.0, rev = 0.0;
      for (int b = 0; b < kFit; ++b) own += lk[b] * Bk[b], rev += lj[b] * Bj[b];
      const double P = (coef_[j].area * own + Ak * rev) * bonds_.inv_xi[i];
      double p[3];
      cross3(&bonds_.n[3 * i], t, p);
      for (int c = 0; c < 3; ++c) fr[c] += P * p[c];
    }
    for (int c = 0; c < 3; ++c) shear_f_[6 * std::size_t(k) + 3 + c] += fr[c];
  }
  const Index n_pts = cloud_.n_points();
#pragma omp parallel for schedule(static)
  for (Index P = 0; P < n_pts; ++P)
    for (Index k = cloud_.owner_offset[P]; k < cloud_.owner_offset[P + 1]; ++k)
      for (int c = 0; c < 6; ++c) f[kDofsPerPoint * P + c] += shear_f_[6 * std::size_t(k) + c];
}

}  // namespace pdshell
