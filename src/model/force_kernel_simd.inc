// One SIMD variant of the two force phases (force_kernel.hpp), written with GCC/Clang vector
// extensions: one lane per bond, W bonds of one family at a time. Included by force_kernel.cpp
// once per instruction set with
//   PDSHELL_SIMD_NS      namespace of this variant (holding W, V, M, I and the loads below)
//   PDSHELL_SIMD_TARGET  function attribute that selects the instruction set
// The arithmetic is that of the scalar kernel in force_kernel.cpp, bond by bond; only the order
// of the family sums differs (W lane sums, then the lanes in order), the same for any thread count.

namespace PDSHELL_SIMD_NS {

// Provided by the includer in this namespace, for this instruction set: W, the vector types
// V (W doubles), M (W int64 lane masks), I (W int32 indices), and
//   V gather(const double* base, I idx)       base[idx[l]]
//   I gather(const Index* base, I idx)        base[idx[l]]
//   V load(const double* p)  I load(const Index* p)   W consecutive values
//   void load3(const double* p, V& x, V& y, V& z)      W consecutive 3-vectors
//   M nonzero(const std::uint8_t* p)                    ~0 where p[l] != 0
//   V load_first(const double* p, int rem)  I load_first(const Index* p, int rem)
//   void load3_first(const double* p, int rem, V& x, V& y, V& z)
//                                   the same for the first rem < W lanes, 0 in the others

#define PDSHELL_SIMD_FN PDSHELL_SIMD_TARGET [[gnu::always_inline]] inline

PDSHELL_SIMD_FN V splat(double x) {
  V v;
  for (int l = 0; l < W; ++l) v[l] = x;
  return v;
}

PDSHELL_SIMD_FN double hsum(V v) {
  double s = 0.0;
  for (int l = 0; l < W; ++l) s += v[l];
  return s;
}

PDSHELL_SIMD_FN V select(M m, V x) { return reinterpret_cast<V>(m & reinterpret_cast<M>(x)); }

// Lanes of the chunk of bonds [c, c + W) of a family ending at b1: in a family's last chunk
// the lanes past its end read nothing (masked loads give 0; ξ reads 1 there, so every lane stays
// finite) and are masked out like broken bonds, so there is no scalar remainder loop.
struct Lanes {
  M live;   // ~0 for lanes inside the family
  int rem;  // lanes inside the family
  bool full;
};

struct LaneTable {
  M live[W + 1];
  LaneTable() {
    for (int rem = 1; rem <= W; ++rem)
      for (int l = 0; l < W; ++l) live[rem][l] = l < rem ? -1 : 0;
  }
};
inline const LaneTable lane_table;

PDSHELL_SIMD_FN Lanes lanes(BondIndex c, BondIndex b1) {
  const int rem = b1 - c < W ? static_cast<int>(b1 - c) : W;
  return {lane_table.live[rem], rem, rem == W};
}

// Per-bond data of a chunk (0 in the lanes past the family's end).
PDSHELL_SIMD_FN V bond_values(const double* p, BondIndex c, const Lanes& ln) {
  return ln.full ? load(p + c) : load_first(p + c, ln.rem);
}
// Bond lengths ξ or their inverses 1/ξ of a chunk (1 in the lanes past the family's end).
PDSHELL_SIMD_FN V bond_lengths(const double* p, BondIndex c, const Lanes& ln) {
  if (ln.full) return load(p + c);
  const V x = load_first(p + c, ln.rem);
  return reinterpret_cast<V>((ln.live & reinterpret_cast<M>(x)) |
                             (~ln.live & reinterpret_cast<M>(splat(1.0))));
}
// The bond vectors (t or n) of a chunk, x, y, z components.
PDSHELL_SIMD_FN void bond_vectors(const double* p, BondIndex c, const Lanes& ln, V& x, V& y, V& z) {
  if (ln.full) return load3(p + 3 * c, x, y, z);
  load3_first(p + 3 * c, ln.rem, x, y, z);
}
PDSHELL_SIMD_FN I bond_indices(const Index* p, BondIndex c, const Lanes& ln) {
  return ln.full ? load(p + c) : load_first(p + c, ln.rem);
}
PDSHELL_SIMD_FN M intact_mask(const std::uint8_t* intact, BondIndex c, const Lanes& ln) {
  if (ln.full) return nonzero(intact + c);
  M m;
  for (int l = 0; l < W; ++l) m[l] = l < ln.rem && intact[c + l] ? -1 : 0;
  return m;
}

// A chunk's bond frames: t, n, p = n x t and ξ, 1/ξ. Stored (t, n, ξ, 1/ξ streamed), or for a
// flat model (Args::flat) from the positions: d = x_j − x_k, t = d/ξ (times the stored 1/ξ),
// ξ = |d|²/ξ, n the common normal — the same frames to round-off (checked when the model is
// built), with 56 bytes per bond less to stream. No division or square root per bond.
// Lanes past the family's end get ξ = 1/ξ = 1 (finite, and masked out anyway).
struct Frame {
  V t0, t1, t2, n0, n1, n2, p0, p1, p2, xi, inv;
};
struct OwnerPosition {
  V x0, x1, x2;
};
template <bool Flat>
PDSHELL_SIMD_FN OwnerPosition owner_position(const Args& a, Index P) {
  if constexpr (!Flat) return {splat(0.0), splat(0.0), splat(0.0)};
  const double* x = a.x + 3 * P;
  return {splat(x[0]), splat(x[1]), splat(x[2])};
}
template <bool Flat>
PDSHELL_SIMD_FN Frame frame(const Args& a, BondIndex c, const Lanes& ln, I jt,
                            const OwnerPosition& xk) {
  Frame f;
  if constexpr (Flat) {
    const I j3 = jt * 3;
    const V d0 = gather(a.x, j3) - xk.x0, d1 = gather(a.x + 1, j3) - xk.x1,
            d2 = gather(a.x + 2, j3) - xk.x2;
    f.inv = bond_lengths(a.inv_xi, c, ln);
    f.t0 = d0 * f.inv, f.t1 = d1 * f.inv, f.t2 = d2 * f.inv;
    f.xi = (d0 * d0 + d1 * d1 + d2 * d2) * f.inv;  // |d|² / |d| (used by phase 2 only)
    f.n0 = splat(a.normal[0]), f.n1 = splat(a.normal[1]), f.n2 = splat(a.normal[2]);
  } else {
    bond_vectors(a.t, c, ln, f.t0, f.t1, f.t2);
    bond_vectors(a.n, c, ln, f.n0, f.n1, f.n2);
    f.xi = bond_lengths(a.xi, c, ln);  // phase 2 only
    f.inv = bond_lengths(a.inv_xi, c, ln);
  }
  f.p0 = f.n1 * f.t2 - f.n2 * f.t1, f.p1 = f.n2 * f.t0 - f.n0 * f.t2;
  f.p2 = f.n0 * f.t1 - f.n1 * f.t0;
  return f;
}

// Phase 1 (force_kernel.hpp `dilatations`), and with Forces the θ-independent part of phase 2
// too (`dilatations_and_forces`): one pass over owner k's bonds gives θ_k, θb_k and the forces
// and moments of the B, Bα, S, Bb and C terms (a.f_owner[6k..6k+5]); only the Π terms are left
// for the pass after θ is known.
template <bool Forces, bool Thermal, bool Identity, bool UnitWeight, bool Flat>
PDSHELL_SIMD_TARGET void dilatation_force_body(const Args& a, Index k0, Index k1, double* theta,
                                               double* theta_b) {
  const double* q = a.q;
  const double* T = a.T;
  const Index* op = a.owner_point;
  const double* cf = &a.coef[0].pi;  // field f of owner j at cf[8 j + f]
  for (Index k = k0; k < k1; ++k) {
    const Index P = op[k];
    const double* qk = q + kDofsPerPoint * P;
    const V u0 = splat(qk[0]), u1 = splat(qk[1]), u2 = splat(qk[2]);
    const V r0 = splat(qk[3]), r1 = splat(qk[4]), r2 = splat(qk[5]);
    const OwnerPosition xk = owner_position<Flat>(a, P);
    const double TP = Thermal ? T[P] : 0.0;
    const double alpha = a.alpha[k];
    const Coefficients ck = a.coef[k];
    const double Ak = ck.area;
    V s = splat(0.0), sb = splat(0.0);
    V fu0 = splat(0.0), fu1 = fu0, fu2 = fu0, fr0 = fu0, fr1 = fu0, fr2 = fu0;
    const BondIndex b0 = a.offset[k], b1 = a.offset[k + 1];
    for (BondIndex c = b0; c < b1; c += W) {
      const Lanes ln = lanes(c, b1);
      const I jo = bond_indices(a.nbr, c, ln);
      const I jt = Identity ? jo : gather(op, jo);
      const I jq = jt * kDofsPerPoint;
      const I jc = jo * 8;
      const M ok = intact_mask(a.intact, c, ln);
      const Frame g = frame<Flat>(a, c, ln, jt, xk);
      const V &t0 = g.t0, &t1 = g.t1, &t2 = g.t2, &n0 = g.n0, &n1 = g.n1, &n2 = g.n2;
      const V &p0 = g.p0, &p1 = g.p1, &p2 = g.p2, &xi = g.xi, &inv = g.inv;
      const V v0 = gather(q, jq), v1 = gather(q + 1, jq), v2 = gather(q + 2, jq);
      const V w0 = gather(q + 3, jq), w1 = gather(q + 4, jq), w2 = gather(q + 5, jq);
      const V d0 = v0 - u0, d1 = v1 - u1, d2 = v2 - u2;
      const V s0 = w0 + r0, s1 = w1 + r1, s2 = w2 + r2;
      const V h0 = w0 - r0, h1 = w1 - r1, h2 = w2 - r2;
      const V e = (d0 * t0 + d1 * t1 + d2 * t2) * inv;
      const V lambda = (d0 * p0 + d1 * p1 + d2 * p2) * inv;
      const V eb = (h0 * p0 + h1 * p1 + h2 * p2) * inv;
      const V gamma = (d0 * n0 + d1 * n1 + d2 * n2) * inv + 0.5 * (s0 * p0 + s1 * p1 + s2 * p2);
      const V drill = 0.5 * (s0 * n0 + s1 * n1 + s2 * n2) - lambda;
      const V Aj_all = gather(cf + 7, jc);
      const V Aj = select(ok, Aj_all);
      V TT = splat(0.0);
      if constexpr (Thermal) TT = 0.5 * (TP + gather(T, jt));
      // Phase 1: the mechanical strain e − α_k T_kj.
      s += (Thermal ? e - alpha * TT : e) * Aj;
      sb += eb * Aj;
      if constexpr (!Forces) continue;
      // Phase 2 without the Π terms.
      const V om = select(ok, UnitWeight ? splat(1.0) : bond_values(a.weight, c, ln));
      V ftm = (ck.b * Aj_all + gather(cf + 1, jc) * Ak) * e;
      if constexpr (Thermal) ftm -= (ck.ba * Aj_all + gather(cf + 2, jc) * Ak) * TT;
      const V ft = om * ftm;
      const V ws = om * (ck.s * Aj_all + gather(cf + 3, jc) * Ak) * gamma;
      const V fp = om * (ck.bb * Aj_all + gather(cf + 5, jc) * Ak) * eb - 0.5 * xi * ws;
      const V fn = -xi * om * (ck.c * Aj_all + gather(cf + 6, jc) * Ak) * drill;
      fu0 += ft * t0 + ws * n0;
      fu1 += ft * t1 + ws * n1;
      fu2 += ft * t2 + ws * n2;
      fr0 += fp * p0 + fn * n0;
      fr1 += fp * p1 + fn * n1;
      fr2 += fp * p2 + fn * n2;
    }
    const double dh = a.d[k] * a.owner_thickness[k];
    theta[k] = Thermal ? dh * hsum(s) + 2.0 * alpha * TP : dh * hsum(s);
    theta_b[k] = dh * hsum(sb);
    if constexpr (Forces) {
      double* fo = a.f_owner + kDofsPerPoint * std::int64_t{k};
      fo[0] = hsum(fu0), fo[1] = hsum(fu1), fo[2] = hsum(fu2);
      fo[3] = hsum(fr0), fo[4] = hsum(fr1), fo[5] = hsum(fr2);
    }
  }
}

// Phase 2 after dilatation_force_body: the Π terms, added to the owners' f_owner.
template <bool Identity, bool Flat>
PDSHELL_SIMD_TARGET void pi_force_body(const Args& a, Index p0, Index p1, double* f) {
  const Index* op = a.owner_point;
  const double* cf = &a.coef[0].pi;
  for (Index P = p0; P < p1; ++P) {
    const OwnerPosition xk = owner_position<Flat>(a, P);
    double fk[kDofsPerPoint] = {};
    for (Index k = a.owner_offset[P]; k < a.owner_offset[P + 1]; ++k) {
      const double* fo = a.f_owner + kDofsPerPoint * std::int64_t{k};
      for (int c = 0; c < kDofsPerPoint; ++c) fk[c] += fo[c];
      const Coefficients ck = a.coef[k];
      const double Ak = ck.area;
      V fu0 = splat(0.0), fu1 = fu0, fu2 = fu0, fr0 = fu0, fr1 = fu0, fr2 = fu0;
      const BondIndex b0 = a.offset[k], b1 = a.offset[k + 1];
      for (BondIndex c = b0; c < b1; c += W) {
        const Lanes ln = lanes(c, b1);
        const I jo = bond_indices(a.nbr, c, ln);
        const I jt = Identity ? jo : gather(op, jo);
        const I jc = jo * 8;
        const M ok = intact_mask(a.intact, c, ln);
        const Frame g = frame<Flat>(a, c, ln, jt, xk);
        const V Aj = gather(cf + 7, jc);
        const V iv = select(ok, g.inv);
        const V ft = (ck.pi * Aj + gather(cf + 0, jc) * Ak) * iv;
        const V fp = (ck.pib * Aj + gather(cf + 4, jc) * Ak) * iv;
        fu0 += ft * g.t0, fu1 += ft * g.t1, fu2 += ft * g.t2;
        fr0 += fp * g.p0, fr1 += fp * g.p1, fr2 += fp * g.p2;
      }
      fk[0] += hsum(fu0), fk[1] += hsum(fu1), fk[2] += hsum(fu2);
      fk[3] += hsum(fr0), fk[4] += hsum(fr1), fk[5] += hsum(fr2);
    }
    for (int c = 0; c < kDofsPerPoint; ++c) f[kDofsPerPoint * P + c] = fk[c];
  }
}

template <bool Forces, bool UnitWeight, bool Flat>
PDSHELL_SIMD_TARGET void dilatations_of(const Args& a, Index k0, Index k1, double* th,
                                        double* thb) {
  // One owner per point (a single part, no joints): the neighbour's point is its owner index.
  if (a.thermal)
    dilatation_force_body<Forces, true, false, UnitWeight, Flat>(a, k0, k1, th, thb);
  else if (a.one_owner_per_point)
    dilatation_force_body<Forces, false, true, UnitWeight, Flat>(a, k0, k1, th, thb);
  else
    dilatation_force_body<Forces, false, false, UnitWeight, Flat>(a, k0, k1, th, thb);
}

PDSHELL_SIMD_TARGET void dilatations(const Args& a, Index k0, Index k1, double* th, double* thb) {
  // ω is not read without the forces.
  a.flat ? dilatations_of<false, true, true>(a, k0, k1, th, thb)
         : dilatations_of<false, true, false>(a, k0, k1, th, thb);
}

PDSHELL_SIMD_TARGET void dilatations_and_forces(const Args& a, Index k0, Index k1, double* th,
                                                double* thb) {
  if (a.unit_weight)
    a.flat ? dilatations_of<true, true, true>(a, k0, k1, th, thb)
           : dilatations_of<true, true, false>(a, k0, k1, th, thb);
  else
    a.flat ? dilatations_of<true, false, true>(a, k0, k1, th, thb)
           : dilatations_of<true, false, false>(a, k0, k1, th, thb);
}

PDSHELL_SIMD_TARGET void theta_forces(const Args& a, Index p0, Index p1, double* f) {
  const bool id = a.one_owner_per_point;
  if (a.flat)
    id ? pi_force_body<true, true>(a, p0, p1, f) : pi_force_body<false, true>(a, p0, p1, f);
  else
    id ? pi_force_body<true, false>(a, p0, p1, f) : pi_force_body<false, false>(a, p0, p1, f);
}

#undef PDSHELL_SIMD_FN

}  // namespace PDSHELL_SIMD_NS
