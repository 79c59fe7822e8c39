// The five bond measures of docs/model.md §2 in global form, for one bond k -> j with its unit
// vectors t (in-plane direction) and n (bond normal), p = n x t:
//   e = Δu·t/ξ,  e_b = Δr·p/ξ,  γ = Δu·n/ξ + (r_k + r_j)·p/2,  D = (r_k + r_j)·n/2 − Δu·p/ξ.
// One definition for the energies, the bond energy release rates and the resultants; the force
// kernels (force_kernel.cpp and its SIMD include) write the same arithmetic inline, fused with the
// forces.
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

struct BondMeasures {
  double e, eb, gamma, drill;
  double p[3];
};

// qk, qj: the two points' 6 DOFs; xi: the reference bond length.
inline BondMeasures measure(const double* qk, const double* qj, const double* t, const double* n,
                            double xi) {
  BondMeasures m;
  cross3(n, t, m.p);
  const double du[3] = {qj[0] - qk[0], qj[1] - qk[1], qj[2] - qk[2]};
  const double dr[3] = {qj[3] - qk[3], qj[4] - qk[4], qj[5] - qk[5]};
  const double sr[3] = {qj[3] + qk[3], qj[4] + qk[4], qj[5] + qk[5]};
  const double inv = 1.0 / xi;
  m.e = dot3(du, t) * inv;
  const double lambda = dot3(du, m.p) * inv;
  m.eb = dot3(dr, m.p) * inv;
  m.gamma = dot3(du, n) * inv + 0.5 * dot3(sr, m.p);
  m.drill = 0.5 * dot3(sr, n) - lambda;
  return m;
}

}  // namespace pdshell
