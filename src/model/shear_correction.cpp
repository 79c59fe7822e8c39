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
// parallel over owners with per-owner results, so results do not depend on the thread count. A
// distributed model completes K and λ of its halo owners from their processes after the first
// two (the dilatation exchange, as θ).
#include <cmath>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "model/bond_measures.hpp"
#include "model/shell_model.hpp"

namespace pdshell {

namespace {
constexpr int kFit = 7;  // unknowns of an owner's curvature fit
constexpr int kFrame = 7;  // per owner: a1, a2 (the tangent frame), 1/δ

// t·K·t of a symmetric tensor stored as (xx, yy, zz, xy, xz, yz).
[[gnu::always_inline]] inline double quad(const double* K, const double* t) {
  return K[0] * t[0] * t[0] + K[1] * t[1] * t[1] + K[2] * t[2] * t[2] +
         2.0 * (K[3] * t[0] * t[1] + K[4] * t[0] * t[2] + K[5] * t[1] * t[2]);
}

// The fit's basis of a bond with direction t (global) and length ξ in an owner's frame F
// (a1, a2, 1/δ).
[[gnu::always_inline]] inline void basis(const double* t, double xi, const double* F, double* B) {
  const double c = F[0] * t[0] + F[1] * t[1] + F[2] * t[2];
  const double s = F[3] * t[0] + F[4] * t[1] + F[5] * t[2];
  const double r = xi * F[6];
  B[0] = c * c, B[1] = s * s, B[2] = 2.0 * c * s;
  const double rc = r * c, rs = r * s;
  B[3] = rc * B[0], B[4] = rs * B[0], B[5] = rc * B[1], B[6] = rs * B[1];
}

// Completes the owners of a distributed model's halo (whose families live on other processes) in a
// per-owner array of `n` values each, through the dilatation exchange (pairs of per-owner arrays).
void exchange_owner_values(const std::function<void(double*, double*)>& exchange, double* v,
                           int n, Index n_own) {
  std::vector<double> a(n_own), b(n_own);
  for (int c = 0; c < n; c += 2) {
    for (Index k = 0; k < n_own; ++k) {
      a[k] = v[std::size_t(n) * k + c];
      b[k] = c + 1 < n ? v[std::size_t(n) * k + c + 1] : 0.0;
    }
    exchange(a.data(), b.data());
    for (Index k = 0; k < n_own; ++k) {
      v[std::size_t(n) * k + c] = a[k];
      if (c + 1 < n) v[std::size_t(n) * k + c + 1] = b[k];
    }
  }
}

}  // namespace

void ShellModel::shear_curvatures(const double* q) const {
  const Index n_own = cloud_.n_owners();
  if (shear_key_.size() != std::size_t(n_own)) {  // first call: frames, empty fits
    shear_key_.assign(n_own, ~std::uint64_t{0});
    shear_R_.assign(3 * kFit * std::size_t(n_own), 0.0);
    shear_frame_.resize(kFrame * std::size_t(n_own));
    for (Index k = 0; k < n_own; ++k) {
      const Vec3 n = cloud_.owner_normal[k], a1 = cloud_.owner_tangent[k], a2 = n.cross(a1);
      double* F = &shear_frame_[kFrame * std::size_t(k)];
      for (int a = 0; a < 3; ++a) F[a] = a1[a], F[3 + a] = a2[a];
      F[6] = 1.0 / cloud_.parts[cloud_.owner_part[k]].delta();
    }
    shear_K_.resize(6 * std::size_t(n_own));
    shear_L_.resize(kFit * std::size_t(n_own));
    shear_f_.resize(6 * std::size_t(n_own));
  }
  const auto& op = cloud_.owner_point;
  const double* const area = cloud_.owner_area.data();
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < n_own; ++k) {
    const double* F = &shear_frame_[kFrame * std::size_t(k)];
    const BondIndex b0 = bonds_.offset[k], b1 = bonds_.offset[k + 1];
    // The fit's normal matrix changes only with the family's intact bonds.
    std::uint64_t key = 0;
    for (BondIndex i = b0; i < b1; ++i)
      if (bonds_.intact[i]) key = key * 1000003u + std::uint64_t(i - b0 + 1);
    double* R = &shear_R_[3 * kFit * std::size_t(k)];
    if (key != shear_key_[k]) {
      Eigen::Matrix<double, kFit, kFit> G = Eigen::Matrix<double, kFit, kFit>::Zero();
      for (BondIndex i = b0; i < b1; ++i) {
        if (!bonds_.intact[i]) continue;
        Eigen::Matrix<double, kFit, 1> B;
        basis(&bonds_.t[3 * i], bonds_.xi[i], F, B.data());
        G += area[bonds_.nbr[i]] * B * B.transpose();
      }
      // A pseudo-inverse: a family with too few bond directions gets the least-norm fit.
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
    for (BondIndex i = b0; i < b1; ++i) {
      const Index j = bonds_.nbr[i];
      const double* t = &bonds_.t[3 * i];
      double p[3];
      cross3(&bonds_.n[3 * i], t, p);
      const double* qj = q + kDofsPerPoint * op[j];
      const double eb = ((qj[3] - qk[3]) * p[0] + (qj[4] - qk[4]) * p[1] + (qj[5] - qk[5]) * p[2]) *
                        bonds_.inv_xi[i];
      const double web = bonds_.intact[i] ? area[j] * eb : 0.0;
      double B[kFit];
      basis(t, bonds_.xi[i], F, B);
      for (int x = 0; x < kFit; ++x) r[x] += web * B[x];
    }
    double kap[3] = {};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < kFit; ++b) kap[a] += R[kFit * a + b] * r[b];
    // K = κ11 a1 a1ᵀ + κ22 a2 a2ᵀ + κ12 (a1 a2ᵀ + a2 a1ᵀ), as (xx, yy, zz, xy, xz, yz).
    const double* a1 = F;
    const double* a2 = F + 3;
    auto comp = [&](int a, int b) {
      return kap[0] * a1[a] * a1[b] + kap[1] * a2[a] * a2[b] + kap[2] * (a1[a] * a2[b] + a2[a] * a1[b]);
    };
    double* K = &shear_K_[6 * std::size_t(k)];
    K[0] = comp(0, 0), K[1] = comp(1, 1), K[2] = comp(2, 2);
    K[3] = comp(0, 1), K[4] = comp(0, 2), K[5] = comp(1, 2);
  }
  if (dilatation_exchange_) exchange_owner_values(dilatation_exchange_, shear_K_.data(), 6, n_own);
}

double ShellModel::shear_correction(BondIndex i, Index k, Index j) const {
  const double* t = &bonds_.t[3 * i];
  return -bonds_.xi[i] / 12.0 *
         (quad(&shear_K_[6 * std::size_t(j)], t) - quad(&shear_K_[6 * std::size_t(k)], t));
}

void ShellModel::add_shear_correction_forces(const double* q, double* f) const {
  const Index n_own = cloud_.n_owners();
  const auto& op = cloud_.owner_point;
  // Pass 2: the direct forces of γc − γ, and σ_k → λ_k = G⁻¹ (σ_k, 0).
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < n_own; ++k) {
    const double* F = &shear_frame_[kFrame * std::size_t(k)];
    const double* qk = q + kDofsPerPoint * op[k];
    const double Sk = coef_[k].s, Ak = coef_[k].area;
    double sig[3] = {}, fk[6] = {};
    for (BondIndex i = bonds_.offset[k]; i < bonds_.offset[k + 1]; ++i) {
      const Index j = bonds_.nbr[i];
      const double* t = &bonds_.t[3 * i];
      const double* nb = &bonds_.n[3 * i];
      const double xi = bonds_.xi[i];
      double p[3];
      cross3(nb, t, p);
      const double* qj = q + kDofsPerPoint * op[j];
      const double gamma =
          ((qj[0] - qk[0]) * nb[0] + (qj[1] - qk[1]) * nb[1] + (qj[2] - qk[2]) * nb[2]) *
              bonds_.inv_xi[i] +
          0.5 * ((qj[3] + qk[3]) * p[0] + (qj[4] + qk[4]) * p[1] + (qj[5] + qk[5]) * p[2]);
      const double corr = shear_correction(i, k, j);
      const double cs = bonds_.intact[i]
                            ? bonds_.weight[i] * (Sk * coef_[j].area + coef_[j].s * Ak)
                            : 0.0;
      const double dws = cs * corr;
      for (int c = 0; c < 3; ++c) {
        fk[c] += dws * nb[c];
        fk[3 + c] -= 0.5 * xi * dws * p[c];
      }
      const double g = cs * (gamma + corr) * xi * xi / 12.0;
      double B[kFit];  // (c², s², 2cs) of k's frame: ∂(t·K_k·t)/∂κ_k
      basis(t, xi, F, B);
      for (int x = 0; x < 3; ++x) sig[x] += g * B[x];
    }
    const double* R = &shear_R_[3 * kFit * std::size_t(k)];
    double* lam = &shear_L_[kFit * std::size_t(k)];
    for (int b = 0; b < kFit; ++b)
      lam[b] = R[b] * sig[0] + R[kFit + b] * sig[1] + R[2 * kFit + b] * sig[2];
    for (int c = 0; c < 6; ++c) shear_f_[6 * std::size_t(k) + c] = fk[c];
  }
  if (dilatation_exchange_) exchange_owner_values(dilatation_exchange_, shear_L_.data(), kFit, n_own);
  // Pass 3: the forces through K (k's fit and, by the reverse bond, j's), then per point.
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < n_own; ++k) {
    const double* Fk = &shear_frame_[kFrame * std::size_t(k)];
    const double Ak = coef_[k].area;
    const double* lk = &shear_L_[kFit * std::size_t(k)];
    double fr[3] = {};
    for (BondIndex i = bonds_.offset[k]; i < bonds_.offset[k + 1]; ++i) {
      const Index j = bonds_.nbr[i];
      const double* t = &bonds_.t[3 * i];
      const double xi = bonds_.xi[i];
      const double mt[3] = {-t[0], -t[1], -t[2]};
      double Bk[kFit], Bj[kFit];
      basis(t, xi, Fk, Bk);
      basis(mt, xi, &shear_frame_[kFrame * std::size_t(j)], Bj);
      const double* lj = &shear_L_[kFit * std::size_t(j)];
      double own = 0.0, rev = 0.0;
      for (int b = 0; b < kFit; ++b) own += lk[b] * Bk[b], rev += lj[b] * Bj[b];
      const double P =
          bonds_.intact[i] ? (coef_[j].area * own + Ak * rev) * bonds_.inv_xi[i] : 0.0;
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
