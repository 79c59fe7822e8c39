// One SIMD variant of the two force phases (force_kernel.hpp), written with GCC/Clang vector
// extensions: one lane per bond, W bonds of one family at a time. Included by force_kernel.cpp
// once per instruction set with
//   PDSHELL_SIMD_NS      namespace of this variant (holding W, V, M, I and the loads below)
//   PDSHELL_SIMD_TARGET  function attribute that selects the instruction set
// The bond measures are model/bond_measures.hpp's; the arithmetic is that of the scalar kernel in
// force_kernel.cpp, bond by bond; only the order of the family sums differs (W lane sums, then
// the lanes in order), the same for any thread count.

namespace PDSHELL_SIMD_NS {

// Provided by the includer in this namespace, for this instruction set: W, the vector types
// V (W doubles), M (W int64 lane masks), I (W int32 indices), and
//   V gather(const double* base, I idx)       base[idx[l]]
//   I gather(const Index* base, I idx)        base[idx[l]]
//   V load(const double* p)  I load(const Index* p)   W consecutive values
//   void load3(const double* p, V& x, V& y, V& z)      W consecutive 3-vectors
//   M nonzero(const std::uint8_t* p)                    ~0 where p[l] != 0
//   double hsum(V v)                  the sum of the lanes, in a fixed order
//   void hsum8(const V* v, double* out)   out[i] = hsum(v[i]), i < 8, the same bits
//   V load_first(const double* p, int rem)  I load_first(const Index* p, int rem)
//   void load3_first(const double* p, int rem, V& x, V& y, V& z)
//                                   the same for the first rem < W lanes, 0 in the others

#define PDSHELL_SIMD_FN PDSHELL_SIMD_TARGET [[gnu::always_inline]] inline

PDSHELL_SIMD_FN V splat(double x) {
  V v;
  for (int l = 0; l < W; ++l) v[l] = x;
  return v;
}

PDSHELL_SIMD_FN V select(M m, V x) { return reinterpret_cast<V>(m & reinterpret_cast<M>(x)); }

// X_k A_j + X_j A_k of a θ-independent coefficient X (field of `Coefficients` at `field`, owner
// j's at field[8 j]). With Args::uniform_coef, X = x A with one x for all owners, so the sum is
// 2 x A_k A_j and nothing is gathered: `xk` is then 2 x A_k (owner_factors).
template <bool Uniform, class Area>
PDSHELL_SIMD_FN V coef_sum(double xk, const double* field, I jc, V Aj, Area Ak) {
  if constexpr (Uniform)
    return xk * Aj;
  else
    return xk * Aj + gather(field, jc) * Ak;
}
// Owner k's factors of coef_sum for b, ba, s, bb, c.
template <bool Uniform>
PDSHELL_SIMD_FN Coefficients owner_factors(const Args& a, const Coefficients& ck) {
  if constexpr (!Uniform) return ck;
  Coefficients f = ck;
  const double two_a = 2.0 * ck.area;
  f.b = two_a * a.unit.b, f.ba = two_a * a.unit.ba, f.s = two_a * a.unit.s;
  f.bb = two_a * a.unit.bb, f.c = two_a * a.unit.c;
  return f;
}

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
// A family's last chunk reads W bond states as a full one does, the ones past the family's end
// (the next family's, still inside the array) masked out; only the array's last chunk builds the
// mask lane by lane. (A lane-by-lane mask in every family's last chunk cost a chain of compares
// and branches per owner.)
PDSHELL_SIMD_FN M intact_mask(const Args& a, BondIndex c, const Lanes& ln) {
  const std::uint8_t* intact = a.intact;
  if (ln.full) return nonzero(intact + c);
  if (c + W <= a.n_bonds) return ln.live & nonzero(intact + c);
  M m;
  for (int l = 0; l < W; ++l) m[l] = l < ln.rem && intact[c + l] ? -1 : 0;
  return m;
}

// A chunk's bond frames: t, n, p = n x t and ξ, 1/ξ. Stored (t, n, ξ, 1/ξ streamed), or for a
// flat model (Args::flat) from the positions: d = x_j − x_k, t = d/ξ (times the stored 1/ξ),
// ξ = |d|²/ξ, n the common normal — the same frames to round-off (checked when the model is
// built), with 56 bytes per bond less to stream. No division or square root per bond.
// A planar model (Args::planar: flat in the plane z = const, n = e_z) has t_z = 0, n = e_z and
// p = (−t_y, t_x, 0): its components are not formed at all (the dot and accumulate helpers
// below), about a third of the arithmetic per bond less.
// Lanes past the family's end get ξ = 1/ξ = 1 (finite, and masked out anyway).
enum Geometry { kStored, kFlat, kPlanar };
struct Frame {
  V t0, t1, t2, n0, n1, n2, p0, p1, p2, xi, inv;
};
struct OwnerPosition {
  V x0, x1, x2;
};
template <int G>
PDSHELL_SIMD_FN OwnerPosition owner_position(const Args& a, Index P) {
  if constexpr (G == kStored) return {splat(0.0), splat(0.0), splat(0.0)};
  const double* x = a.x + 3 * P;
  return {splat(x[0]), splat(x[1]), splat(x[2])};
}
template <int G>
PDSHELL_SIMD_FN Frame frame(const Args& a, BondIndex c, const Lanes& ln, I jt,
                            const OwnerPosition& xk) {
  Frame f{};  // 0 in what the planar frame does not form (t2, n, p)
  if constexpr (G == kPlanar) {
    const I j3 = jt * 3;
    const V d0 = gather(a.x, j3) - xk.x0, d1 = gather(a.x + 1, j3) - xk.x1;
    f.inv = bond_lengths(a.inv_xi, c, ln);
    f.t0 = d0 * f.inv, f.t1 = d1 * f.inv;
    f.xi = (d0 * d0 + d1 * d1) * f.inv;
    return f;  // t2, n, p: implied (planar)
  } else if constexpr (G == kFlat) {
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
// v·t, v·p, v·n of 3-vectors v = (v0, v1, v2) in a chunk's frames.
template <int G>
PDSHELL_SIMD_FN V dot_t(const Frame& f, V v0, V v1, V v2) {
  if constexpr (G == kPlanar)
    return v0 * f.t0 + v1 * f.t1;
  else
    return v0 * f.t0 + v1 * f.t1 + v2 * f.t2;
}
template <int G>
PDSHELL_SIMD_FN V dot_p(const Frame& f, V v0, V v1, V v2) {
  if constexpr (G == kPlanar)
    return v1 * f.t0 - v0 * f.t1;
  else
    return v0 * f.p0 + v1 * f.p1 + v2 * f.p2;
}
template <int G>
PDSHELL_SIMD_FN V dot_n(const Frame& f, V v0, V v1, V v2) {
  if constexpr (G == kPlanar)
    return v2;
  else
    return v0 * f.n0 + v1 * f.n1 + v2 * f.n2;
}
// x t + y n, and x p + y n, as 3-vectors (r0, r1, r2).
template <int G>
PDSHELL_SIMD_FN void t_plus_n(const Frame& f, V x, V y, V& r0, V& r1, V& r2) {
  if constexpr (G == kPlanar)
    r0 = x * f.t0, r1 = x * f.t1, r2 = y;
  else
    r0 = x * f.t0 + y * f.n0, r1 = x * f.t1 + y * f.n1, r2 = x * f.t2 + y * f.n2;
}
template <int G>
PDSHELL_SIMD_FN void p_plus_n(const Frame& f, V x, V y, V& r0, V& r1, V& r2) {
  if constexpr (G == kPlanar)
    r0 = -x * f.t1, r1 = x * f.t0, r2 = y;
  else
    r0 = x * f.p0 + y * f.n0, r1 = x * f.p1 + y * f.n1, r2 = x * f.p2 + y * f.n2;
}
// r += x t, and r += x p (the planar frame: t_z = p_z = 0, p = (−t_y, t_x)).
template <int G>
PDSHELL_SIMD_FN void add_t(const Frame& f, V x, V& r0, V& r1, V& r2) {
  r0 += x * f.t0, r1 += x * f.t1;
  if constexpr (G != kPlanar) r2 += x * f.t2;
}
template <int G>
PDSHELL_SIMD_FN void add_p(const Frame& f, V x, V& r0, V& r1, V& r2) {
  if constexpr (G == kPlanar)
    r0 -= x * f.t1, r1 += x * f.t0;
  else
    r0 += x * f.p0, r1 += x * f.p1, r2 += x * f.p2;
}

// Phase 1 (force_kernel.hpp `dilatations`), and with Forces the θ-independent part of phase 2
// too (`dilatations_and_forces`): one pass over owner k's bonds gives θ_k, θb_k and the forces
// and moments of the B, Bα, S, Bb and C terms (a.f_owner[6k..6k+5]); only the Π terms are left
// for the pass after θ is known.
template <bool Forces, bool Thermal, bool Identity, bool UnitWeight, int G, bool Uniform,
          bool OneArea, bool Dil>
PDSHELL_SIMD_TARGET void dilatation_force_body(const Args& a, Index k0, Index k1, double* theta,
                                               double* theta_b) {
  const double* q = a.q;
  const double* T = a.T;
  const Index* op = a.owner_point;
  const double* cf = &a.coef[0].pi;  // field f of owner j at cf[8 j + f]
  // The curvature coupling's k_n per bond: only stored frames can be curved.
  const bool kn = G == kStored && a.kn;
  const bool drill_u = a.drill_u;
  const double* const dw = a.dil_weight;
  for (Index k = k0; k < k1; ++k) {
    const Index P = op[k];
    const double* qk = q + kDofsPerPoint * P;
    const V u0 = splat(qk[0]), u1 = splat(qk[1]), u2 = splat(qk[2]);
    const V r0 = splat(qk[3]), r1 = splat(qk[4]), r2 = splat(qk[5]);
    const OwnerPosition xk = owner_position<G>(a, P);
    const double TP = Thermal ? T[P] : 0.0;
    const double alpha = a.alpha[k];
    const Coefficients ck = owner_factors<Uniform>(a, a.coef[k]);
    const double Ak = ck.area;
    V s = splat(0.0), sb = splat(0.0);
    V fu0 = splat(0.0), fu1 = fu0, fu2 = fu0, fr0 = fu0, fr1 = fu0, fr2 = fu0;
    const BondIndex b0 = a.offset[k], b1 = a.offset[k + 1];
    // This family's ω and k_n, indexed by c − b0 (Args::family_weight: often a shared slice).
    const double* wk = nullptr;
    if constexpr (Forces && !UnitWeight) wk = a.family_weight + a.weight_start[k];
    const double* const knk = kn ? a.family_kn + a.kn_start[k] : nullptr;
    for (BondIndex c = b0; c < b1; c += W) {
      const Lanes ln = lanes(c, b1);
      const I jo = bond_indices(a.nbr, c, ln);
      const I jt = Identity ? jo : gather(op, jo);
      const I jq = jt * kDofsPerPoint;
      const I jc = jo * 8;
      const M ok = intact_mask(a, c, ln);
      const Frame g = frame<G>(a, c, ln, jt, xk);
      const V &xi = g.xi, &inv = g.inv;
      const V v0 = gather(q, jq), v1 = gather(q + 1, jq), v2 = gather(q + 2, jq);
      const V w0 = gather(q + 3, jq), w1 = gather(q + 4, jq), w2 = gather(q + 5, jq);
      const V d0 = v0 - u0, d1 = v1 - u1, d2 = v2 - u2;
      const V s0 = w0 + r0, s1 = w1 + r1, s2 = w2 + r2;
      const V h0 = w0 - r0, h1 = w1 - r1, h2 = w2 - r2;
      const BondStrains<V> m =
          bond_measures(dot_t<G>(g, d0, d1, d2), dot_p<G>(g, d0, d1, d2), dot_n<G>(g, d0, d1, d2),
                        dot_p<G>(g, h0, h1, h2), dot_p<G>(g, s0, s1, s2), dot_n<G>(g, s0, s1, s2),
                        inv);
      const V &e = m.e, &eb = m.eb, &gamma = m.gamma, &drill = m.drill;
      const V Aj_all = OneArea ? splat(a.area) : gather(cf + 7, jc);  // equal bits either way
      V Aj = select(ok, Aj_all);
      if constexpr (Dil) Aj *= bond_values(dw, c, ln);  // ν A_j (Args::dil_weight)
      V TT = splat(0.0);
      if constexpr (Thermal) TT = 0.5 * (TP + gather(T, jt));
      // Phase 1: the mechanical strain e − α_k T_kj.
      s += (Thermal ? e - alpha * TT : e) * Aj;
      sb += eb * Aj;
      if constexpr (!Forces) continue;
      // Phase 2 without the Π terms.
      const V om = select(ok, UnitWeight ? splat(1.0) : bond_values(wk, c - b0, ln));
      V ftm = coef_sum<Uniform>(ck.b, cf + 1, jc, Aj_all, Ak) * e;
      if constexpr (Thermal) ftm -= coef_sum<Uniform>(ck.ba, cf + 2, jc, Aj_all, Ak) * TT;
      const V bbc = coef_sum<Uniform>(ck.bb, cf + 5, jc, Aj_all, Ak);
      V ebc = eb;
      if (kn) {  // the curvature coupling −2 bb k_n (e − αT) e_b (the scalar kernel's)
        const V kc = bond_values(knk, c - b0, ln);
        ftm -= bbc * kc * eb;
        ebc -= kc * (Thermal ? e - alpha * TT : e);
      }
      const V ft = om * ftm;
      const V ws = om * coef_sum<Uniform>(ck.s, cf + 3, jc, Aj_all, Ak) * gamma;
      const V fp = om * bbc * ebc - 0.5 * xi * ws;
      const V fn = -xi * om * coef_sum<Uniform>(ck.c, cf + 6, jc, Aj_all, Ak) * drill;
      V x0, x1, x2;
      t_plus_n<G>(g, ft, ws, x0, x1, x2);
      fu0 += x0, fu1 += x1, fu2 += x2;
      if (drill_u) {  // a variational drilling term's reaction on u (the scalar kernel's)
        p_plus_n<G>(g, 2.0 * inv * fn, splat(0.0), x0, x1, x2);
        fu0 += x0, fu1 += x1, fu2 += x2;
      }
      p_plus_n<G>(g, fp, fn, x0, x1, x2);
      fr0 += x0, fr1 += x1, fr2 += x2;
    }
    const double dh = a.d[k] * a.owner_thickness[k];
    double sums[8];  // hsum of each
    if constexpr (Forces) {
      const V acc[8] = {s, sb, fu0, fu1, fu2, fr0, fr1, fr2};
      hsum8(acc, sums);
    } else {
      sums[0] = hsum(s), sums[1] = hsum(sb);
    }
    theta[k] = Thermal ? dh * sums[0] + 2.0 * alpha * TP : dh * sums[0];
    theta_b[k] = dh * sums[1];
    if constexpr (Forces) {
      if (a.pi_out) set_pi(a, k, theta[k], theta_b[k], a.T ? a.T[P] : 0.0);
      double* fo = a.f_owner + kDofsPerPoint * std::int64_t{k};
      for (int c = 0; c < kDofsPerPoint; ++c) fo[c] = sums[2 + c];
    }
  }
}

// Phase 2 after dilatation_force_body: the Π terms, added to the owners' f_owner.
template <bool Identity, int G, bool OneArea, bool Dil>
PDSHELL_SIMD_TARGET void pi_force_body(const Args& a, Index p0, Index p1, double* f) {
  const Index* op = a.owner_point;
  const double* cf = &a.coef[0].pi;
  for (Index P = p0; P < p1; ++P) {
    const OwnerPosition xk = owner_position<G>(a, P);
    double fk[kDofsPerPoint] = {};
    for (Index k = a.owner_offset[P]; k < a.owner_offset[P + 1]; ++k) {
      const double* fo = a.f_owner + kDofsPerPoint * std::int64_t{k};
      for (int c = 0; c < kDofsPerPoint; ++c) fk[c] += fo[c];
      const Coefficients ck = a.coef[k];
      const double Ak = ck.area;
      const double* const dw = Dil && a.dil_owner[k] ? a.dil_weight : nullptr;
      V fu0 = splat(0.0), fu1 = fu0, fu2 = fu0, fr0 = fu0, fr1 = fu0, fr2 = fu0;
      const BondIndex b0 = a.offset[k], b1 = a.offset[k + 1];
      for (BondIndex c = b0; c < b1; c += W) {
        const Lanes ln = lanes(c, b1);
        const I jo = bond_indices(a.nbr, c, ln);
        const I jt = Identity ? jo : gather(op, jo);
        const I jc = jo * 8;
        const M ok = intact_mask(a, c, ln);
        const Frame g = frame<G>(a, c, ln, jt, xk);
        const V Aj = OneArea ? splat(a.area) : gather(cf + 7, jc);
        const V iv = select(ok, g.inv);
        V ft, fp;
        if (Dil && dw) {  // ν_kj A_j weighs j in θ_k, ν_jk A_k weighs k in θ_j (Args::dil_weight)
          const V Ajd = Aj * bond_values(dw, c, ln);
          const V Akd = Ak * bond_values(a.dil_weight_rev, c, ln);
          ft = (ck.pi * Ajd + gather(cf + 0, jc) * Akd) * iv;
          fp = (ck.pib * Ajd + gather(cf + 4, jc) * Akd) * iv;
        } else {
          ft = (ck.pi * Aj + gather(cf + 0, jc) * Ak) * iv;
          fp = (ck.pib * Aj + gather(cf + 4, jc) * Ak) * iv;
        }
        add_t<G>(g, ft, fu0, fu1, fu2);
        add_p<G>(g, fp, fr0, fr1, fr2);
      }
      fk[0] += hsum(fu0), fk[1] += hsum(fu1), fk[2] += hsum(fu2);
      fk[3] += hsum(fr0), fk[4] += hsum(fr1), fk[5] += hsum(fr2);
    }
    for (int c = 0; c < kDofsPerPoint; ++c) f[kDofsPerPoint * P + c] = fk[c];
  }
}

// Calls fn(r0, r1, dil) for the maximal runs [r0, r1) of [i0, i1) on which dil(i) is constant,
// in order (owners or points with and without dilatation weights, Args::dil_owner: the families
// far from an edge then read no ν at all).
template <class Pred, class Fn>
PDSHELL_SIMD_FN void dilatation_runs(Index i0, Index i1, Pred&& dil, Fn&& fn) {
  for (Index r0 = i0; r0 < i1;) {
    const bool d = dil(r0);
    Index r1 = r0 + 1;
    while (r1 < i1 && dil(r1) == d) ++r1;
    fn(r0, r1, d);
    r0 = r1;
  }
}

// The paths that vary from call to call: a thermal model (Args::thermal) runs the general owner
// lookup; otherwise Identity (Args::one_owner_per_point) takes the neighbour's point as its owner
// index.
template <bool Forces, bool UnitWeight, int G, bool Uniform, bool OneArea, bool Identity, bool Dil>
PDSHELL_SIMD_TARGET void dilatations_run(const Args& a, Index k0, Index k1, double* th,
                                         double* thb) {
  if (a.thermal)
    dilatation_force_body<Forces, true, false, UnitWeight, G, Uniform, OneArea, Dil>(a, k0, k1, th,
                                                                                     thb);
  else
    dilatation_force_body<Forces, false, Identity, UnitWeight, G, Uniform, OneArea, Dil>(a, k0, k1,
                                                                                         th, thb);
}
// Phase 1 (with Forces: dilatations_and_forces) on one model's paths, over runs of owners with
// and without dilatation weights (dilatation_runs).
template <bool Forces, bool UnitWeight, int G, bool Uniform, bool OneArea, bool Identity>
PDSHELL_SIMD_TARGET void dilatation_pass(const Args& a, Index k0, Index k1, double* th,
                                         double* thb) {
  if (!a.dil_weight)
    return dilatations_run<Forces, UnitWeight, G, Uniform, OneArea, Identity, false>(a, k0, k1,
                                                                                     th, thb);
  dilatation_runs(k0, k1, [&](Index k) { return a.dil_owner[k] != 0; },
                  [&](Index r0, Index r1, bool dil) {
                    dil ? dilatations_run<Forces, UnitWeight, G, Uniform, OneArea, Identity, true>(
                              a, r0, r1, th, thb)
                        : dilatations_run<Forces, UnitWeight, G, Uniform, OneArea, Identity,
                                          false>(a, r0, r1, th, thb);
                  });
}

// Phase 2's Π terms on one model's paths, over runs of points with and without an owner that
// has dilatation weights.
template <int G, bool OneArea, bool Identity>
PDSHELL_SIMD_TARGET void theta_pass(const Args& a, Index p0, Index p1, double* f) {
  if (!a.dil_weight) return pi_force_body<Identity, G, OneArea, false>(a, p0, p1, f);
  auto dil = [&](Index P) {
    for (Index k = a.owner_offset[P]; k < a.owner_offset[P + 1]; ++k)
      if (a.dil_owner[k]) return true;
    return false;
  };
  dilatation_runs(p0, p1, dil, [&](Index r0, Index r1, bool d) {
    d ? pi_force_body<Identity, G, OneArea, true>(a, r0, r1, f)
      : pi_force_body<Identity, G, OneArea, false>(a, r0, r1, f);
  });
}

// set_pi (force_kernel.cpp) is inlined here and into dilatation_force_body alike.
PDSHELL_SIMD_TARGET void pi_coefficients(const Args& a, Index k0, Index k1, const double* theta,
                                         const double* theta_b) {
  pi_coefficients_of(a, k0, k1, theta, theta_b);
}

// The dispatch table of this instruction set: the passes of every combination of paths.
// Phase 1 alone reads neither ω nor the coefficients (unit weight, general coefficients); one
// area matters only with uniform coefficients (phase 1) and in the Π pass.
#define PDSHELL_ID(...) {&__VA_ARGS__<false>, &__VA_ARGS__<true>}
template <bool UnitWeight, int G, bool Uniform, bool OneArea>
struct ForcesOf {
  template <bool Identity>
  PDSHELL_SIMD_TARGET static void run(const Args& a, Index k0, Index k1, double* th, double* thb) {
    dilatation_pass<true, UnitWeight, G, Uniform, OneArea, Identity>(a, k0, k1, th, thb);
  }
};
template <int G>
struct DilatationsOf {
  template <bool Identity>
  PDSHELL_SIMD_TARGET static void run(const Args& a, Index k0, Index k1, double* th, double* thb) {
    dilatation_pass<false, true, G, false, false, Identity>(a, k0, k1, th, thb);
  }
};
template <int G, bool OneArea>
struct ThetaOf {
  template <bool Identity>
  PDSHELL_SIMD_TARGET static void run(const Args& a, Index p0, Index p1, double* f) {
    theta_pass<G, OneArea, Identity>(a, p0, p1, f);
  }
};
#define PDSHELL_FORCES(UW, G)                                                        \
  {PDSHELL_ID(ForcesOf<UW, G, false, false>::run), PDSHELL_ID(ForcesOf<UW, G, true, false>::run), \
   PDSHELL_ID(ForcesOf<UW, G, true, true>::run)}
inline Kernels kernels(const Paths& p) {
  // [unit weight][frames][0 general, 1 uniform, 2 uniform + one area][identity]
  static const DilatationFn forces[2][3][3][2] = {
      {PDSHELL_FORCES(false, kStored), PDSHELL_FORCES(false, kFlat), PDSHELL_FORCES(false, kPlanar)},
      {PDSHELL_FORCES(true, kStored), PDSHELL_FORCES(true, kFlat), PDSHELL_FORCES(true, kPlanar)}};
  // [frames][identity]
  static const DilatationFn dilatations[3][2] = {PDSHELL_ID(DilatationsOf<kStored>::run),
                                                 PDSHELL_ID(DilatationsOf<kFlat>::run),
                                                 PDSHELL_ID(DilatationsOf<kPlanar>::run)};
  // [frames][one area][identity]
  static const ForceFn theta[3][2][2] = {
      {PDSHELL_ID(ThetaOf<kStored, false>::run), PDSHELL_ID(ThetaOf<kStored, true>::run)},
      {PDSHELL_ID(ThetaOf<kFlat, false>::run), PDSHELL_ID(ThetaOf<kFlat, true>::run)},
      {PDSHELL_ID(ThetaOf<kPlanar, false>::run), PDSHELL_ID(ThetaOf<kPlanar, true>::run)}};
  const int g = static_cast<int>(p.frames), id = p.one_owner_per_point;
  const int u = p.uniform_coef ? (p.one_area ? 2 : 1) : 0;
  return {dilatations[g][id], forces[p.unit_weight][g][u][id], theta[g][p.one_area][id],
          pi_coefficients};
}
#undef PDSHELL_FORCES
#undef PDSHELL_ID

#undef PDSHELL_SIMD_FN

}  // namespace PDSHELL_SIMD_NS
