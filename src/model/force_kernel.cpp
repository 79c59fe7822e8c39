#include "model/force_kernel.hpp"

#include "model/bond_measures.hpp"

#include <cstdlib>
#include <cstring>

// GCC only: the SIMD paths use GCC's vector extensions (__builtin_shuffle); clang (the fuzz
// build) compiles the baseline kernel.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define PDSHELL_KERNEL_X86 1
#include <immintrin.h>
#endif

namespace pdshell::kernel {

namespace {

// Owner k's Π and Πb (Args::pi_out) from θ_k, θb_k and the temperature of k's point. Always
// inlined, so that each instruction set compiles it once into its fused pass and once into its
// separate pass (pi_coefficients_of) with the same FMA contraction: the two give the same bits.
[[gnu::always_inline]] inline void set_pi(const Args& a, Index k, double theta, double theta_b,
                                          double T) {
  const double A = a.owner_area[k], h = a.owner_thickness[k], d = a.d[k];
  a.pi_out[k].pi = A * d * (2.0 * a.a1[k] * theta - a.a2[k] * T) * h;
  a.pi_out[k].pib = A * d * (2.0 * a.ab[k] * theta_b) * h;
}
// The separate pass of set_pi over owners [k0, k1) (force_kernel.hpp pi_coefficients).
[[gnu::always_inline]] inline void pi_coefficients_of(const Args& a, Index k0, Index k1,
                                                      const double* theta, const double* theta_b) {
  for (Index k = k0; k < k1; ++k)
    set_pi(a, k, theta[k], theta_b[k], a.T ? a.T[a.owner_point[k]] : 0.0);
}

// The scalar kernel (baseline x86-64 and any other target): the reference arithmetic, bond by
// bond, that the SIMD variants (force_kernel_simd.inc) repeat lane by lane. A broken bond is
// skipped as in the SIMD lanes, by a zero weight (μ selects; the result is the same).
// Phase 1 (dilatations), and with Forces also phase 2's θ-independent terms
// (force_kernel.hpp dilatations_and_forces).
template <bool Thermal, bool Forces>
void dilatation_force_scalar(const Args& a, Index k0, Index k1, double* theta, double* theta_b) {
  const double* q = a.q;
  const double* T = a.T;
  const Index* op = a.owner_point;
  const double* const kn = a.kn;  // the curvature coupling's k_n per bond, or none
  for (Index k = k0; k < k1; ++k) {
    const Index P = op[k];
    const double* qk = q + kDofsPerPoint * P;
    const double TP = Thermal ? T[P] : 0.0;
    const double alpha = a.alpha[k];
    const Coefficients& ck = a.coef[k];
    const double Ak = ck.area;
    const double* const dw = a.dil_weight && a.dil_owner[k] ? a.dil_weight : nullptr;
    double s = 0.0, sb = 0.0, fk[kDofsPerPoint] = {};
    for (BondIndex i = a.offset[k]; i < a.offset[k + 1]; ++i) {
      const Index j = a.nbr[i];
      const Index Q = op[j];
      const double* qj = q + kDofsPerPoint * Q;
      const double* t = a.t + 3 * i;
      const double* n = a.n + 3 * i;
      const double p[3] = {n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2],
                           n[0] * t[1] - n[1] * t[0]};
      const double xi = a.xi[i];
      const double inv = a.inv_xi[i];
      const double d[3] = {qj[0] - qk[0], qj[1] - qk[1], qj[2] - qk[2]};
      const double sr[3] = {qj[3] + qk[3], qj[4] + qk[4], qj[5] + qk[5]};
      const double dr[3] = {qj[3] - qk[3], qj[4] - qk[4], qj[5] - qk[5]};
      const BondStrains<double> m = bond_measures(dot3(d, t), dot3(d, p), dot3(d, n), dot3(dr, p),
                                                  dot3(sr, p), dot3(sr, n), inv);
      const double e = m.e, eb = m.eb, gamma = m.gamma, drill = m.drill;
      const Coefficients& cj = a.coef[j];
      const double Aj = cj.area;
      const bool ok = a.intact[i];
      const double TT = Thermal ? 0.5 * (TP + T[Q]) : 0.0;
      const double Ad = dw ? Aj * dw[i] : Aj;  // ν A_j
      s += ok ? (e - alpha * TT) * Ad : 0.0;
      sb += ok ? eb * Ad : 0.0;
      if constexpr (!Forces) continue;
      const double om = ok ? a.weight[i] : 0.0;
      double ftm = (ck.b * Aj + cj.b * Ak) * e;
      if constexpr (Thermal) ftm -= (ck.ba * Aj + cj.ba * Ak) * TT;
      const double bbc = ck.bb * Aj + cj.bb * Ak;
      double ebc = eb;
      if (kn) {  // the curvature coupling −2 bb k_n (e − αT) e_b
        ftm -= bbc * kn[i] * eb;
        ebc -= kn[i] * (Thermal ? e - alpha * TT : e);
      }
      const double ft = om * ftm;
      const double ws = om * (ck.s * Aj + cj.s * Ak) * gamma;
      const double fp = om * bbc * ebc - 0.5 * xi * ws;
      const double fn = -xi * om * (ck.c * Aj + cj.c * Ak) * drill;
      for (int c = 0; c < 3; ++c) {
        fk[c] += ft * t[c] + ws * n[c];
        fk[3 + c] += fp * p[c] + fn * n[c];
      }
      if (a.drill_u) {  // a variational drilling term's reaction on u: −∂(C ξ D²)/∂u_k = 2 fn p/ξ
        const double fd = 2.0 * inv * fn;
        for (int c = 0; c < 3; ++c) fk[c] += fd * p[c];
      }
    }
    const double dh = a.d[k] * a.owner_thickness[k];
    theta[k] = Thermal ? dh * s + 2.0 * alpha * TP : dh * s;
    theta_b[k] = dh * sb;
    if constexpr (Forces) {
      if (a.pi_out) set_pi(a, k, theta[k], theta_b[k], a.T ? a.T[P] : 0.0);
      for (int c = 0; c < kDofsPerPoint; ++c)
        a.f_owner[kDofsPerPoint * std::int64_t{k} + c] = fk[c];
    }
  }
}

// Phase 2's Π terms, added to the owners' f_owner (force_kernel.hpp theta_forces).
void pi_force_scalar(const Args& a, Index p0, Index p1, double* f) {
  for (Index P = p0; P < p1; ++P) {
    double fk[kDofsPerPoint] = {};
    for (Index k = a.owner_offset[P]; k < a.owner_offset[P + 1]; ++k) {
      for (int c = 0; c < kDofsPerPoint; ++c)
        fk[c] += a.f_owner[kDofsPerPoint * std::int64_t{k} + c];
      const Coefficients& ck = a.coef[k];
      const double Ak = ck.area;
      const double* const dw = a.dil_weight && a.dil_owner[k] ? a.dil_weight : nullptr;
      for (BondIndex i = a.offset[k]; i < a.offset[k + 1]; ++i) {
        const Index j = a.nbr[i];
        const double* t = a.t + 3 * i;
        const double* n = a.n + 3 * i;
        const double p[3] = {n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2],
                             n[0] * t[1] - n[1] * t[0]};
        const Coefficients& cj = a.coef[j];
        const double Aj = cj.area;
        const double iv = a.intact[i] ? a.inv_xi[i] : 0.0;
        // ν_kj A_j weighs j in θ_k, ν_jk A_k weighs k in θ_j
        const double Ajd = dw ? Aj * dw[i] : Aj, Akd = dw ? Ak * a.dil_weight_rev[i] : Ak;
        const double ft = (ck.pi * Ajd + cj.pi * Akd) * iv;
        const double fp = (ck.pib * Ajd + cj.pib * Akd) * iv;
        for (int c = 0; c < 3; ++c) {
          fk[c] += ft * t[c];
          fk[3 + c] += fp * p[c];
        }
      }
    }
    for (int c = 0; c < kDofsPerPoint; ++c) f[kDofsPerPoint * P + c] = fk[c];
  }
}

void dilatations_baseline(const Args& a, Index k0, Index k1, double* th, double* thb) {
  if (a.thermal)
    dilatation_force_scalar<true, false>(a, k0, k1, th, thb);
  else
    dilatation_force_scalar<false, false>(a, k0, k1, th, thb);
}
void dilatations_and_forces_baseline(const Args& a, Index k0, Index k1, double* th, double* thb) {
  if (a.thermal)
    dilatation_force_scalar<true, true>(a, k0, k1, th, thb);
  else
    dilatation_force_scalar<false, true>(a, k0, k1, th, thb);
}

void pi_coefficients_baseline(const Args& a, Index k0, Index k1, const double* theta,
                              const double* theta_b) {
  pi_coefficients_of(a, k0, k1, theta, theta_b);
}

// The scalar kernel's table: one path (it reads every array).
Kernels scalar_kernels(const Paths&) {
  return {dilatations_baseline, dilatations_and_forces_baseline, pi_force_scalar,
          pi_coefficients_baseline};
}

struct Impl {
  Kernels (*kernels)(const Paths&);
  const char* name;
};

}  // namespace

#ifdef PDSHELL_KERNEL_X86
// Gathers and loads for the SIMD variants (force_kernel_simd.inc).
namespace avx2 {
constexpr int W = 4;
typedef double V __attribute__((vector_size(32)));
typedef std::int64_t M __attribute__((vector_size(32)));
typedef std::int32_t I __attribute__((vector_size(16)));
#define PDSHELL_AVX2 [[gnu::target("avx2,fma")]] [[gnu::always_inline]] inline
PDSHELL_AVX2 V gather(const double* base, I idx) {
  return reinterpret_cast<V>(_mm256_mask_i32gather_pd(
      _mm256_setzero_pd(), base, reinterpret_cast<__m128i>(idx), _mm256_set1_pd(-1.0), 8));
}
PDSHELL_AVX2 I gather(const Index* base, I idx) {
  return reinterpret_cast<I>(_mm_mask_i32gather_epi32(
      _mm_setzero_si128(), base, reinterpret_cast<__m128i>(idx), _mm_set1_epi32(-1), 4));
}
PDSHELL_AVX2 V load(const double* p) { return reinterpret_cast<V>(_mm256_loadu_pd(p)); }
PDSHELL_AVX2 I load(const Index* p) {
  return reinterpret_cast<I>(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}
// x, y, z of the 4 3-vectors held in a, b, c (12 consecutive values).
PDSHELL_AVX2 void deinterleave3(V a, V b, V c, V& x, V& y, V& z) {
  x = __builtin_shuffle(__builtin_shuffle(a, b, M{0, 3, 6, 0}), c, M{0, 1, 2, 5});
  y = __builtin_shuffle(__builtin_shuffle(a, b, M{1, 4, 7, 0}), c, M{0, 1, 2, 6});
  z = __builtin_shuffle(__builtin_shuffle(a, b, M{2, 5, 0, 0}), c, M{0, 1, 4, 7});
}
// x, y, z of 4 consecutive 3-vectors (p[0..11]).
PDSHELL_AVX2 void load3(const double* p, V& x, V& y, V& z) {
  deinterleave3(load(p), load(p + 4), load(p + 8), x, y, z);
}
// The first `rem` (< 4) of 4 consecutive values, 0 in the other lanes (masked: nothing past
// them is read).
PDSHELL_AVX2 __m256i first_lanes(int cnt) {
  return _mm256_cmpgt_epi64(_mm256_set1_epi64x(cnt), _mm256_setr_epi64x(0, 1, 2, 3));
}
PDSHELL_AVX2 V load_first(const double* p, int rem) {
  return reinterpret_cast<V>(_mm256_maskload_pd(p, first_lanes(rem)));
}
PDSHELL_AVX2 I load_first(const Index* p, int rem) {
  const __m128i m = _mm_cmpgt_epi32(_mm_set1_epi32(rem), _mm_setr_epi32(0, 1, 2, 3));
  return reinterpret_cast<I>(_mm_maskload_epi32(p, m));
}
// load3 of the first `rem` (< 4) 3-vectors, 0 in the other lanes.
PDSHELL_AVX2 void load3_first(const double* p, int rem, V& x, V& y, V& z) {
  const int n = 3 * rem;
  const V a = reinterpret_cast<V>(_mm256_maskload_pd(p, first_lanes(n)));
  const V b = reinterpret_cast<V>(_mm256_maskload_pd(p + 4, first_lanes(n - 4)));
  const V c = reinterpret_cast<V>(_mm256_maskload_pd(p + 8, first_lanes(n - 8)));
  deinterleave3(a, b, c, x, y, z);
}
// ~0 where p[l] != 0, l < 4.
PDSHELL_AVX2 M nonzero(const std::uint8_t* p) {
  std::int32_t w;
  std::memcpy(&w, p, sizeof w);
  const M m = reinterpret_cast<M>(_mm256_cvtepu8_epi64(_mm_cvtsi32_si128(w)));
  return m != 0;
}
// The sum of the lanes as a tree: (v0 + v2) + (v1 + v3). A left-to-right sum is a chain of
// W − 1 dependent adds with a lane extract each; taken once per owner and accumulator, it cost
// as much as the Π pass's bond loop (perf, 300² plate).
PDSHELL_AVX2 double hsum(V v) {
  typedef double V2 __attribute__((vector_size(16)));
  const V2 h = V2{v[0], v[1]} + V2{v[2], v[3]};
  return h[0] + h[1];
}
// out[i] = hsum(v[i]) for 4 vectors at once, with the same additions in the same order (so the
// same bits): the lanes transposed while they are added, 4 shuffles and 3 adds for all four.
PDSHELL_AVX2 void hsum4(const V* v, double* out) {
  const __m256d a = reinterpret_cast<__m256d>(v[0]), b = reinterpret_cast<__m256d>(v[1]),
                c = reinterpret_cast<__m256d>(v[2]), d = reinterpret_cast<__m256d>(v[3]);
  // [a0+a2, a1+a3, b0+b2, b1+b3] and the same of c, d.
  const __m256d p =
      _mm256_add_pd(_mm256_permute2f128_pd(a, b, 0x20), _mm256_permute2f128_pd(a, b, 0x31));
  const __m256d q =
      _mm256_add_pd(_mm256_permute2f128_pd(c, d, 0x20), _mm256_permute2f128_pd(c, d, 0x31));
  // [a, c, b, d]
  const __m256d r = _mm256_add_pd(_mm256_unpacklo_pd(p, q), _mm256_unpackhi_pd(p, q));
  out[0] = r[0], out[1] = r[2], out[2] = r[1], out[3] = r[3];
}
// The same for 8 vectors.
PDSHELL_AVX2 void hsum8(const V* v, double* out) {
  hsum4(v, out);
  hsum4(v + 4, out + 4);
}
#undef PDSHELL_AVX2
}  // namespace avx2
namespace avx512 {
constexpr int W = 8;
typedef double V __attribute__((vector_size(64)));
typedef std::int64_t M __attribute__((vector_size(64)));
typedef std::int32_t I __attribute__((vector_size(32)));
#define PDSHELL_AVX512 \
  [[gnu::target("avx512f,avx512vl,avx512dq,avx2,fma")]] [[gnu::always_inline]] inline
PDSHELL_AVX512 V gather(const double* base, I idx) {
  return reinterpret_cast<V>(
      _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, reinterpret_cast<__m256i>(idx), base, 8));
}
PDSHELL_AVX512 I gather(const Index* base, I idx) {
  return reinterpret_cast<I>(_mm256_mask_i32gather_epi32(
      _mm256_setzero_si256(), base, reinterpret_cast<__m256i>(idx), _mm256_set1_epi32(-1), 4));
}
PDSHELL_AVX512 V load(const double* p) { return reinterpret_cast<V>(_mm512_loadu_pd(p)); }
PDSHELL_AVX512 I load(const Index* p) {
  return reinterpret_cast<I>(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
}
// x, y, z of the 8 3-vectors held in a, b, c (24 consecutive values).
PDSHELL_AVX512 void deinterleave3(V a, V b, V c, V& x, V& y, V& z) {
  x = __builtin_shuffle(__builtin_shuffle(a, b, M{0, 3, 6, 9, 12, 15, 0, 0}), c,
                        M{0, 1, 2, 3, 4, 5, 10, 13});
  y = __builtin_shuffle(__builtin_shuffle(a, b, M{1, 4, 7, 10, 13, 0, 0, 0}), c,
                        M{0, 1, 2, 3, 4, 8, 11, 14});
  z = __builtin_shuffle(__builtin_shuffle(a, b, M{2, 5, 8, 11, 14, 0, 0, 0}), c,
                        M{0, 1, 2, 3, 4, 9, 12, 15});
}
// x, y, z of 8 consecutive 3-vectors (p[0..23]).
PDSHELL_AVX512 void load3(const double* p, V& x, V& y, V& z) {
  deinterleave3(load(p), load(p + 8), load(p + 16), x, y, z);
}
// The first `rem` (< 8) of 8 consecutive values, 0 in the other lanes (masked: nothing past
// them is read).
PDSHELL_AVX512 __mmask8 first_lanes(int cnt) {
  return cnt <= 0 ? 0 : cnt >= 8 ? 0xFF : static_cast<__mmask8>((1u << cnt) - 1);
}
PDSHELL_AVX512 V load_first(const double* p, int rem) {
  return reinterpret_cast<V>(_mm512_maskz_loadu_pd(first_lanes(rem), p));
}
PDSHELL_AVX512 I load_first(const Index* p, int rem) {
  return reinterpret_cast<I>(_mm256_maskz_loadu_epi32(first_lanes(rem), p));
}
// load3 of the first `rem` (< 8) 3-vectors, 0 in the other lanes.
PDSHELL_AVX512 void load3_first(const double* p, int rem, V& x, V& y, V& z) {
  const int n = 3 * rem;
  const V a = reinterpret_cast<V>(_mm512_maskz_loadu_pd(first_lanes(n), p));
  const V b = reinterpret_cast<V>(_mm512_maskz_loadu_pd(first_lanes(n - 8), p + 8));
  const V c = reinterpret_cast<V>(_mm512_maskz_loadu_pd(first_lanes(n - 16), p + 16));
  deinterleave3(a, b, c, x, y, z);
}
// ~0 where p[l] != 0, l < 8.
PDSHELL_AVX512 M nonzero(const std::uint8_t* p) {
  std::int64_t w;
  std::memcpy(&w, p, sizeof w);
  const M m = reinterpret_cast<M>(_mm512_maskz_cvtepu8_epi64(0xFF, _mm_cvtsi64_si128(w)));
  return m != 0;
}
// The sum of the lanes as a tree: ((v0 + v4) + (v2 + v6)) + ((v1 + v5) + (v3 + v7)).
PDSHELL_AVX512 double hsum(V v) {
  typedef double V4 __attribute__((vector_size(32)));
  typedef double V2 __attribute__((vector_size(16)));
  const V4 q = V4{v[0], v[1], v[2], v[3]} + V4{v[4], v[5], v[6], v[7]};
  const V2 h = V2{q[0], q[1]} + V2{q[2], q[3]};
  return h[0] + h[1];
}
// out[i] = hsum(v[i]) for 8 vectors at once, with the same additions in the same order (so the
// same bits): the lanes transposed while they are added, 14 shuffles and 7 adds for all eight
// (hsum one by one: 48 instructions).
PDSHELL_AVX512 void hsum8(const V* v, double* out) {
  // (Vector-extension shuffles: GCC 12's _mm512_shuffle_f64x2 and unpack intrinsics warn of an
  // "uninitialized" operand at every use.)
  // Pairs (a, b): [a0+a4, a1+a5, a2+a6, a3+a7, b0+b4, b1+b5, b2+b6, b3+b7].
  V p[4];
  for (int i = 0; i < 4; ++i)
    p[i] = __builtin_shuffle(v[2 * i], v[2 * i + 1], M{0, 1, 2, 3, 8, 9, 10, 11}) +
           __builtin_shuffle(v[2 * i], v[2 * i + 1], M{4, 5, 6, 7, 12, 13, 14, 15});
  // [A0+A2, A1+A3] of a, b, c, d (A_l = a_l + a_{l+4}), and of e, f, g, h.
  const V q0 = __builtin_shuffle(p[0], p[1], M{0, 1, 4, 5, 8, 9, 12, 13}) +
               __builtin_shuffle(p[0], p[1], M{2, 3, 6, 7, 10, 11, 14, 15});
  const V q1 = __builtin_shuffle(p[2], p[3], M{0, 1, 4, 5, 8, 9, 12, 13}) +
               __builtin_shuffle(p[2], p[3], M{2, 3, 6, 7, 10, 11, 14, 15});
  // [a, e, b, f, c, g, d, h]
  const V r = __builtin_shuffle(q0, q1, M{0, 8, 2, 10, 4, 12, 6, 14}) +
              __builtin_shuffle(q0, q1, M{1, 9, 3, 11, 5, 13, 7, 15});
  for (int i = 0; i < 4; ++i) out[i] = r[2 * i], out[4 + i] = r[2 * i + 1];
}
#undef PDSHELL_AVX512
}  // namespace avx512

#define PDSHELL_SIMD_NS avx2
#define PDSHELL_SIMD_TARGET [[gnu::target("avx2,fma")]]
#include "model/force_kernel_simd.inc"
#undef PDSHELL_SIMD_NS
#undef PDSHELL_SIMD_TARGET
#define PDSHELL_SIMD_NS avx512
#define PDSHELL_SIMD_TARGET [[gnu::target("avx512f,avx512vl,avx512dq,avx2,fma")]]
#include "model/force_kernel_simd.inc"
#undef PDSHELL_SIMD_NS
#undef PDSHELL_SIMD_TARGET
#endif

namespace {

std::string& requested_isa() {
  static std::string name;
  return name;
}

Impl select_impl() {
  const Impl baseline{scalar_kernels, "baseline"};
#ifdef PDSHELL_KERNEL_X86
  const Impl avx2{avx2::kernels, "avx2"};
  const Impl avx512{avx512::kernels, "avx512"};
  __builtin_cpu_init();
  const bool has_avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  const bool has_avx512 = has_avx2 && __builtin_cpu_supports("avx512f") &&
                          __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
  const std::string& want = requested_isa();
  if (want == "baseline") return baseline;
  if (want == "avx2") return has_avx2 ? avx2 : baseline;
  if (has_avx512) return avx512;
  if (has_avx2) return avx2;
#endif
  return baseline;
}

const Impl& impl() {
  static const Impl chosen = select_impl();
  return chosen;
}

}  // namespace

Kernels kernels_for(const Paths& paths) { return impl().kernels(paths); }
const char* isa() { return impl().name; }
void request_isa(const std::string& name) { requested_isa() = name; }

}  // namespace pdshell::kernel
