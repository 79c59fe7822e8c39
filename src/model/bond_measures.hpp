// The five bond measures of docs/model.md §2, for one bond k -> j with its unit vectors t
// (in-plane direction) and n (bond normal), p = n x t:
//   e = Δu·t/ξ,  e_b = Δr·p/ξ,  γ = Δu·n/ξ + Σr·p/2,  D = Σr·n/2 − λ,  λ = Δu·p/ξ
// (Δu = u_j − u_k, Δr = r_j − r_k, Σr = r_j + r_k). One definition, `bond_measures`, templated
// on the lane type: double for the scalar kernel, the energies, the bond energy release rates,
// the resultants and the stiffness's gradients (the measures of unit DOF vectors), a SIMD vector
// for force_kernel_simd.inc. Each caller forms the projections on its frame (stored, or built
// from the positions of a flat model) and hands them here, so all share the same arithmetic.
#pragma once

namespace pdshell {

inline double dot3(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline void cross3(const double* a, const double* b, double* c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

template <class T>
struct BondStrains {
  T e, lambda, eb, gamma, drill;
};

// The measures from the projections Δu·t, Δu·p, Δu·n, Δr·p, Σr·p, Σr·n and 1/ξ. Always inlined:
// the SIMD kernels call it from functions compiled for their instruction set.
template <class T>
[[gnu::always_inline]] inline BondStrains<T> bond_measures(T du_t, T du_p, T du_n, T dr_p, T sr_p,
                                                           T sr_n, T inv) {
  BondStrains<T> m;
  m.e = du_t * inv;
  m.lambda = du_p * inv;
  m.eb = dr_p * inv;
  m.gamma = du_n * inv + 0.5 * sr_p;
  m.drill = 0.5 * sr_n - m.lambda;
  return m;
}

struct BondMeasures {
  double e, eb, gamma, drill;
  double p[3];
};

// The measures of a bond with the points' 6 DOFs qk, qj, its stored t, n and length ξ.
inline BondMeasures measure(const double* qk, const double* qj, const double* t, const double* n,
                            double xi) {
  BondMeasures m;
  cross3(n, t, m.p);
  const double du[3] = {qj[0] - qk[0], qj[1] - qk[1], qj[2] - qk[2]};
  const double dr[3] = {qj[3] - qk[3], qj[4] - qk[4], qj[5] - qk[5]};
  const double sr[3] = {qj[3] + qk[3], qj[4] + qk[4], qj[5] + qk[5]};
  const BondStrains<double> s = bond_measures(dot3(du, t), dot3(du, m.p), dot3(du, n),
                                              dot3(dr, m.p), dot3(sr, m.p), dot3(sr, n), 1.0 / xi);
  m.e = s.e, m.eb = s.eb, m.gamma = s.gamma, m.drill = s.drill;
  return m;
}

}  // namespace pdshell
