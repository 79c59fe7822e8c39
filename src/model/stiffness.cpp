#include "model/stiffness.hpp"

#include "model/bond_measures.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace pdshell {
namespace {

using Block = std::array<double, 36>;  // 6x6 row-major: rows of point P, columns of point Q

// Gradients (12 = u_P, r_P, u_Q, r_Q) of the bond measures (model/bond_measures.hpp: the same
// measures, as linear maps; test Stiffness.AssembledMatchesKernelJacobian checks K against the
// force kernel), and the weights w of the bond-pair
// energy Σ ½ w (g·q)² for the unordered pair (both halves).
struct BondHessian {
  // Measures e, e_b, γ, D, and for the curvature coupling's cross term −w_c e e_b the pair
  // e + e_b, e − e_b: −w_c e e_b = ½ (−w_c/2) (e + e_b)² + ½ (w_c/2) (e − e_b)².
  static constexpr int kMax = 6;
  double g[kMax][12];
  double w[kMax];
  bool rotation_rows_only[kMax];
  int count = 4;
};

BondHessian bond_hessian(const ShellModel& model, Index k, BondIndex i, const double* scale,
                         bool preconditioner) {
  const auto& b = model.bonds();
  const auto& c = model.constants();
  const Index j = b.nbr[i];
  const double* t = &b.t[3 * i];
  const double* n = &b.n[3 * i];
  double p[3];
  cross3(n, t, p);
  const double xi = b.xi[i], inv = 1.0 / xi;
  const auto& cloud = model.cloud();
  const double Vj = cloud.owner_thickness[k] * cloud.owner_area[j];
  const double Vk = cloud.owner_thickness[j] * cloud.owner_area[k];
  BondHessian h{};
  // The gradients: the measures (bond_measures) of each unit DOF vector. u_Q = e_a gives Δu = e_a,
  // u_P = e_a gives Δu = −e_a; r_Q = e_a gives Δr = Σr = e_a, r_P = e_a gives Δr = −e_a, Σr = e_a.
  for (int a = 0; a < 3; ++a) {
    const BondStrains<double> uP = bond_measures(-t[a], -p[a], -n[a], 0.0, 0.0, 0.0, inv);
    const BondStrains<double> uQ = bond_measures(t[a], p[a], n[a], 0.0, 0.0, 0.0, inv);
    const BondStrains<double> rP = bond_measures(0.0, 0.0, 0.0, -p[a], p[a], n[a], inv);
    const BondStrains<double> rQ = bond_measures(0.0, 0.0, 0.0, p[a], p[a], n[a], inv);
    const BondStrains<double>* col[4] = {&uP, &rP, &uQ, &rQ};  // columns a, 3 + a, 6 + a, 9 + a
    for (int c = 0; c < 4; ++c) {
      h.g[0][3 * c + a] = col[c]->e;
      h.g[1][3 * c + a] = col[c]->eb;
      h.g[2][3 * c + a] = col[c]->gamma;
      h.g[3][3 * c + a] = col[c]->drill;
    }
  }
  // Energy of the pair: A_k V_j (b ξ e² + bb ξ e_b² + Cs/4 ξ γ² + Ct/2 ξ D²) + (k <-> j).
  const double om = b.weight[i];
  const double sk = om * (scale ? scale[k] : 1.0), sj = om * (scale ? scale[j] : 1.0);
  h.w[0] = 2.0 * xi * (sk * c.A_b[k] * Vj + sj * c.A_b[j] * Vk);
  h.w[1] = 2.0 * xi * (sk * c.A_bb[k] * Vj + sj * c.A_bb[j] * Vk);
  h.w[2] = 0.5 * xi * (sk * c.A_cs[k] * Vj + sj * c.A_cs[j] * Vk);
  if (preconditioner && model.options().shear_correction) {
    // The bond terms without the shear correction's K-coupling (model/shear_correction.cpp) lock
    // a thin shell that the corrected operator does not: as its preconditioner their shear is
    // softened, Cs h²/(h² + 0.02 δ²) (L/h = 1000 at 150²: 152 GMRES iterations, 197 unsoftened,
    // 361 with 0.5 δ²). Not in the Gershgorin row sums (ADR masses, explicit step bound).
    const double hh = std::min(cloud.owner_thickness[k], cloud.owner_thickness[j]);
    const double d = cloud.parts[cloud.owner_part[k]].delta();
    h.w[2] *= hh * hh / (hh * hh + 0.02 * d * d);
  }
  h.w[3] = xi * (sk * c.A_ct[k] * Vj + sj * c.A_ct[j] * Vk);
  h.rotation_rows_only[0] = h.rotation_rows_only[1] = h.rotation_rows_only[2] = false;
  // The drilling term's u rows only where it is variational (the kernel applies no reaction on
  // u otherwise).
  h.rotation_rows_only[3] = !model.options().drilling_variational;
  if (const auto& kn = model.bond_curvature(); !kn.empty() && kn[i] != 0.0) {
    // the pair's coupling energy −2 k_n ξ (bb terms) e e_b = −k_n w[1] e e_b
    const double wc = kn[i] * h.w[1];
    for (int col = 0; col < 12; ++col) {
      h.g[4][col] = h.g[0][col] + h.g[1][col];
      h.g[5][col] = h.g[0][col] - h.g[1][col];
    }
    h.w[4] = -0.5 * wc;
    h.w[5] = 0.5 * wc;
    h.rotation_rows_only[4] = h.rotation_rows_only[5] = false;
    h.count = 6;
  }
  return h;
}

// Adds the rows of point P (first 6 entries of g) of one bond into the (P,P) and (P,Q) blocks.
void add_bond_rows(const BondHessian& h, bool symmetric_drilling, Block& pp, Block& pq) {
  for (int m = 0; m < h.count; ++m) {
    const bool rot_only = h.rotation_rows_only[m] && !symmetric_drilling;
    for (int r = rot_only ? 3 : 0; r < 6; ++r) {
      const double wr = h.w[m] * h.g[m][r];
      if (wr == 0.0) continue;
      for (int col = 0; col < 6; ++col) {
        pp[6 * r + col] += wr * h.g[m][col];
        pq[6 * r + col] += wr * h.g[m][6 + col];
      }
    }
  }
}

// All 6x6 blocks of point P's rows: (neighbour point, block), sorted by point, merged.
// With `scale`, only bonds shorter than keep[part] are used, weighted by scale[owner].
// The bonds' blocks go to a per-thread scratch buffer, and only (point, slot) pairs are sorted:
// std::sort's permutation depends on the comparisons alone, so the merge sums the same blocks in
// the same order as sorting the blocks themselves would (bit for bit), without moving 288-byte
// blocks or allocating per bond.
std::vector<std::pair<Index, Block>> point_row_blocks(const ShellModel& model, Index P,
                                                      bool symmetric_drilling,
                                                      const double* scale = nullptr,
                                                      const double* keep = nullptr,
                                                      bool preconditioner = false) {
  const auto& cloud = model.cloud();
  const auto& b = model.bonds();
  thread_local std::vector<Block> raw;
  thread_local std::vector<std::pair<Index, int>> order;
  raw.assign(1, Block{});
  order.assign(1, {P, 0});
  for (Index k = cloud.owner_offset[P]; k < cloud.owner_offset[P + 1]; ++k) {
    for (BondIndex i = b.offset[k]; i < b.offset[k + 1]; ++i) {
      if (!b.intact[i]) continue;
      if (keep && b.xi[i] > keep[cloud.owner_part[k]]) continue;
      order.push_back({cloud.owner_point[b.nbr[i]], static_cast<int>(raw.size())});
      raw.push_back(Block{});
      add_bond_rows(bond_hessian(model, k, i, scale, preconditioner), symmetric_drilling, raw[0],
                    raw.back());
    }
  }
  std::sort(order.begin(), order.end(),
            [](const auto& a, const auto& c) { return a.first < c.first; });
  std::vector<std::pair<Index, Block>> merged;
  merged.reserve(order.size());
  for (const auto& [Q, slot] : order) {
    const Block& bl = raw[static_cast<std::size_t>(slot)];
    if (!merged.empty() && merged.back().first == Q) {
      for (int e = 0; e < 36; ++e) merged.back().second[e] += bl[e];
    } else {
      merged.push_back({Q, bl});
    }
  }
  return merged;
}

}  // namespace

SparseMatrix assemble_bond_stiffness(const ShellModel& model,
                                     const std::vector<std::int64_t>& dof_map, std::int64_t n_rows,
                                     bool symmetric_drilling, double keep_radius,
                                     const std::vector<Ghost>* ghosts) {
  const Index n_pts = model.n_points();
  const auto& cloud = model.cloud();
  const auto& bonds = model.bonds();
  // Sparsified operator: keep bonds with ξ ≤ keep_radius·Δx and scale each owner's kept bonds
  // so that their Σ ξ V_j (the moment that sets the continuum moduli) equals the full family's.
  std::vector<double> scale, keep;
  if (keep_radius > 0.0) {
    for (const auto& part : cloud.parts) keep.push_back(keep_radius * part.spacing * (1 + 1e-9));
    scale.assign(cloud.n_owners(), 1.0);
    for (Index k = 0; k < cloud.n_owners(); ++k) {
      double all = 0.0, kept = 0.0;
      for (BondIndex i = bonds.offset[k]; i < bonds.offset[k + 1]; ++i) {
        if (!bonds.intact[i]) continue;
        const double m = bonds.xi[i] * cloud.owner_area[bonds.nbr[i]];
        all += m;
        if (bonds.xi[i] <= keep[cloud.owner_part[k]]) kept += m;
      }
      scale[k] = kept > 0.0 ? all / kept : 1.0;
    }
  }
  const double* sp = scale.empty() ? nullptr : scale.data();
  const double* kp = keep.empty() ? nullptr : keep.data();
  // Columns: a ghost's DOF c stands for T[c][d] of its partner's DOFs d (Ghost::T: signs, and
  // the frame rotation on curved surfaces). Rows: a point collects its own rows and, through
  // Tᵀ, those of its ghosts.
  std::vector<const Ghost*> ghost_at(n_pts, nullptr);
  std::vector<std::vector<const Ghost*>> ghosts_of(n_pts);
  if (ghosts)
    for (const auto& g : *ghosts) {
      ghosts_of[g.partner].push_back(&g);
      ghost_at[g.point] = &g;
    }
  // Rows of each point built independently (no races), then concatenated in row order.
  std::vector<std::vector<std::pair<std::int64_t, double>>> rows(static_cast<std::size_t>(n_rows));
#pragma omp parallel for schedule(dynamic, 64)
  for (Index P = 0; P < n_pts; ++P) {
    std::vector<std::pair<Index, const Ghost*>> sources{{P, nullptr}};
    for (const Ghost* g : ghosts_of[P]) sources.push_back({g->point, g});
    for (const auto& [S, g] : sources) {
      const auto blocks = point_row_blocks(model, S, symmetric_drilling, sp, kp, symmetric_drilling);
      for (int r = 0; r < 6; ++r) {  // the target row: P's DOF r
        const std::int64_t row = dof_map[kDofsPerPoint * P + r];
        if (row < 0) continue;
        auto& out = rows[row];
        for (int c = 0; c < 6; ++c) {  // the source's row c, weighted T[c][r] (own: c == r)
          const double rs = g ? g->T(c, r) : (c == r ? 1.0 : 0.0);
          if (rs == 0.0) continue;
          for (const auto& [Q, blk] : blocks) {
            const Ghost* gq = ghost_at[Q];
            for (int col = 0; col < 6; ++col) {
              const double v = blk[6 * c + col];
              if (v == 0.0) continue;
              if (!gq) {
                const std::int64_t cc = dof_map[kDofsPerPoint * Q + col];
                if (cc >= 0) out.push_back({cc, rs * v});
                continue;
              }
              for (int d = 0; d < 6; ++d) {
                const double w = gq->T(col, d);
                const std::int64_t cc = dof_map[kDofsPerPoint * gq->partner + d];
                if (w != 0.0 && cc >= 0) out.push_back({cc, rs * w * v});
              }
            }
          }
        }
      }
    }
    for (int r = 0; r < 6; ++r) {
      const std::int64_t row = dof_map[kDofsPerPoint * P + r];
      if (row < 0) continue;
      auto& out = rows[row];
      std::sort(out.begin(), out.end(),
                [](const auto& a, const auto& b) { return a.first < b.first; });
      std::size_t w = 0;  // merge duplicates (folded ghost entries)
      for (std::size_t k = 0; k < out.size(); ++k) {
        if (w > 0 && out[w - 1].first == out[k].first)
          out[w - 1].second += out[k].second;
        else
          out[w++] = out[k];
      }
      out.resize(w);
    }
  }
  SparseMatrix K(n_rows, n_rows);
  std::int64_t nnz = 0;
  for (const auto& r : rows) nnz += r.size();
  K.resizeNonZeros(nnz);
  auto* outer = K.outerIndexPtr();
  auto* inner = K.innerIndexPtr();
  auto* val = K.valuePtr();
  std::int64_t pos = 0;
  for (std::int64_t r = 0; r < n_rows; ++r) {
    outer[r] = pos;
    for (const auto& [cc, v] : rows[r]) {
      inner[pos] = cc;
      val[pos] = v;
      ++pos;
    }
  }
  outer[n_rows] = pos;
  return K;
}

std::vector<double> stiffness_row_abs_sums(const ShellModel& model) {
  const auto& cloud = model.cloud();
  const auto& b = model.bonds();
  const auto& c = model.constants();
  const Index n_pts = model.n_points();
  std::vector<double> sums(model.n_dofs(), 0.0);
#pragma omp parallel for schedule(dynamic, 64)
  for (Index P = 0; P < n_pts; ++P) {
    const auto blocks = point_row_blocks(model, P, /*symmetric_drilling=*/true);
    for (int r = 0; r < 6; ++r) {
      double s = 0.0;
      for (const auto& [Q, blk] : blocks)
        for (int col = 0; col < 6; ++col) s += std::abs(blk[6 * r + col]);
      sums[kDofsPerPoint * P + r] = s;
    }
  }
  // Dilatation terms: Hessian 2 A_k a1_k g g^T with g = ∂θ_k/∂q (and ab_k with ∂θb_k/∂q).
  // Row i gets |2 A_k a1_k| |g_i| ||g||_1. Serial: it scatters to neighbours.
  const Index n_own = cloud.n_owners();
  const std::vector<double>& nus = b.dil_weight;  // dilatation weights ν (empty: all 1)
  std::vector<double> g;
  std::vector<Index> pts;
  for (Index k = 0; k < n_own; ++k) {
    for (int kind = 0; kind < 2; ++kind) {
      const double coef =
          std::abs(2.0 * cloud.owner_area[k] * (kind == 0 ? c.a1[k] : c.ab[k]));
      if (coef == 0.0) continue;
      const int off = kind == 0 ? 0 : 3;  // translations for θ, rotations for θb
      pts.assign(1, cloud.owner_point[k]);
      g.assign(3, 0.0);
      for (BondIndex i = b.offset[k]; i < b.offset[k + 1]; ++i) {
        if (!b.intact[i]) continue;
        const Index j = b.nbr[i];
        double dir[3];
        if (kind == 0) {
          for (int a = 0; a < 3; ++a) dir[a] = b.t[3 * i + a];
        } else {
          cross3(&b.n[3 * i], &b.t[3 * i], dir);
        }
        const double nu = nus.empty() ? 1.0 : nus[i];
        const double s = c.d[k] * cloud.owner_thickness[k] * cloud.owner_area[j] * nu / b.xi[i];
        pts.push_back(cloud.owner_point[j]);
        for (int a = 0; a < 3; ++a) {
          g.push_back(s * dir[a]);
          g[a] -= s * dir[a];
        }
      }
      double l1 = 0.0;
      for (double v : g) l1 += std::abs(v);
      for (std::size_t m = 0; m < pts.size(); ++m)
        for (int a = 0; a < 3; ++a)
          sums[kDofsPerPoint * pts[m] + off + a] += coef * std::abs(g[3 * m + a]) * l1;
    }
  }
  return sums;
}

}  // namespace pdshell
