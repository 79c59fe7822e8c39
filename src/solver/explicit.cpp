// Explicit dynamics: velocity Verlet with lumped masses (see explicit.hpp for the equations).
#include "solver/explicit.hpp"

#include "core/progress.hpp"
#include "solver/reactions.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>

#include "core/error.hpp"
#include "model/stiffness.hpp"

namespace pdshell {

ExplicitMasses explicit_masses(const StaticProblem& problem) {
  const ShellModel& model = *problem.model;
  const auto& cl = model.cloud();
  const Index n_pts = model.n_points();
  ExplicitMasses M;
  M.mass.assign(n_pts, 0.0);
  M.inertia.assign(n_pts, {});
  std::vector<ExplicitMasses::Inverse> inv(n_pts, ExplicitMasses::Inverse{});
  M.inertia_min.assign(n_pts, 0.0);
  for (Index P = 0; P < n_pts; ++P) {
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    bool free_dof = false;
    for (int a = 0; a < kDofsPerPoint; ++a) free_dof |= !problem.fixed[kDofsPerPoint * P + a];
    for (Index o = cl.owner_offset[P]; o < cl.owner_offset[P + 1]; ++o) {
      const double rho = cl.materials[cl.owner_material[o]].rho;
      if (!(rho > 0.0) && free_dof)
        throw Error("material.rho", fmt::format("explicit dynamics needs a positive density "
                                                "(material '{}' of point {} has rho = {})",
                                                cl.materials[cl.owner_material[o]].name, P, rho));
      const double A = cl.owner_area[o], h = cl.owner_thickness[o];
      const double m = rho * A * h;
      M.mass[P] += m;
      const Eigen::Vector3d n(cl.owner_normal[o][0], cl.owner_normal[o][1], cl.owner_normal[o][2]);
      const Eigen::Matrix3d nn = n * n.transpose();
      I += m * (h * h / 12.0 * (Eigen::Matrix3d::Identity() - nn) + A / 6.0 * nn);
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) M.inertia[P][3 * r + c] = I(r, c);
    if (M.mass[P] <= 0.0) continue;
    M.inertia_min[P] = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues().minCoeff();
    // Inverse on the free rotation DOFs: fixed rows/columns replaced by the identity, then zeroed.
    Eigen::Matrix3d J = I;
    bool fixed_rot[3];
    for (int a = 0; a < 3; ++a) {
      fixed_rot[a] = problem.fixed[kDofsPerPoint * P + 3 + a] != 0;
      if (fixed_rot[a]) J.row(a).setZero(), J.col(a).setZero(), J(a, a) = 1.0;
    }
    Eigen::Matrix3d Ji = J.inverse();
    for (int a = 0; a < 3; ++a)
      if (fixed_rot[a]) Ji.row(a).setZero(), Ji.col(a).setZero();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) inv[P].inertia[3 * r + c] = Ji(r, c);
  }
  for (Index P = 0; P < n_pts; ++P)
    for (int a = 0; a < 3; ++a)
      if (M.mass[P] > 0.0 && !problem.fixed[kDofsPerPoint * std::int64_t{P} + a])
        inv[P].mass[a] = 1.0 / M.mass[P];
  // The distinct records, by their bits, in the order of their first point.
  static_assert(sizeof(ExplicitMasses::Inverse) == 12 * sizeof(std::uint64_t));
  std::map<std::array<std::uint64_t, 12>, std::uint32_t> seen;
  M.inverse_of.resize(n_pts);
  for (Index P = 0; P < n_pts; ++P) {
    std::array<std::uint64_t, 12> key;
    std::memcpy(key.data(), &inv[P], sizeof(ExplicitMasses::Inverse));
    const auto [it, added] = seen.try_emplace(key, static_cast<std::uint32_t>(M.inverse.size()));
    if (added) M.inverse.push_back(inv[P]);
    M.inverse_of[P] = it->second;
  }
  return M;
}

double gershgorin_time_step(const StaticProblem& problem, const ExplicitMasses& M) {
  std::vector<double> S = problem.row_abs_sums();  // folded rows: a bound of the rows of Tᵀ K T
  double w2 = 0.0;
  for (Index P = 0; P < problem.n_owned_points(); ++P) {
    for (int grp = 0; grp < 2; ++grp) {
      double s = 0.0;
      bool any_free = false;
      for (int a = 0; a < 3; ++a) {
        const std::int64_t d = std::int64_t{kDofsPerPoint} * P + 3 * grp + a;
        any_free |= !problem.fixed[d];
        s = std::max(s, S[d]);
      }
      if (!any_free) continue;
      const double m = grp == 0 ? M.mass[P] : M.inertia_min[P];
      if (!(m > 0.0))
        throw Error("material.rho", fmt::format("point {} has free DOFs but no mass", P));
      w2 = std::max(w2, s / m);
    }
  }
  w2 = problem.max(w2);
  if (!(w2 > 0.0))
    throw Error::collective("solver", "explicit: the model has no stiffness on free DOFs");
  return 2.0 / std::sqrt(w2);
}

namespace {
// 1 where x is Inf or NaN: a test on the bits, without a branch.
inline std::uint64_t not_finite(double x) {
  constexpr std::uint64_t exponent = 0x7ff0000000000000ull;
  return (std::bit_cast<std::uint64_t>(x) & exponent) == exponent;
}

// a = M⁻¹ r for point P's six DOFs r[0..5], a[0..5]: free translations times the inverse mass,
// rotations through the inverse inertia restricted to the free rotations (explicit.hpp); 0 on
// fixed ones.
inline void inverse_mass_of(const ExplicitMasses& M, Index P, const double* r, double* a) {
  const ExplicitMasses::Inverse& inv = M.inverse[M.inverse_of[P]];
  const double* im = inv.mass;
  for (int k = 0; k < 3; ++k) a[k] = r[k] * im[k];
  const double* J = inv.inertia;
  for (int k = 0; k < 3; ++k)
    a[3 + k] = J[3 * k] * r[3] + J[3 * k + 1] * r[4] + J[3 * k + 2] * r[5];
}
// The same on the global vectors r, a (point P's DOFs at 6P).
inline void inverse_mass(const ExplicitMasses& M, Index P, const double* r, double* a) {
  const std::int64_t b = std::int64_t{kDofsPerPoint} * P;
  inverse_mass_of(M, P, r + b, a + b);
}

// One DOF's parts of the velocity Verlet step, shared by the separate and the fused passes so
// that both give the same bits. Fixed DOFs keep their v and q.
// The first half kick and the drift: v += dt/2 (a − c v), q += dt v; returns the change of q.
inline double kick_drift(bool fixed, double dt, double c, double a, double& v, double& q) {
  const double vi = fixed ? v : v + 0.5 * dt * (a - c * v);
  const double dq = fixed ? 0.0 : dt * vi;
  v = vi;
  q += dq;
  return dq;
}
// The second half kick: v = (v + dt/2 a) / (1 + c dt/2), damp = 1 / (1 + c dt/2).
inline double end_kick(bool fixed, double dt, double damp, double a, double v) {
  return fixed ? v : (v + 0.5 * dt * a) * damp;
}

// The passes over the DOFs run in blocks of this many points; a block's external work is summed
// in it, and the blocks' sums in order, so that the work does not depend on the number of
// threads (nor on a restart, nor on which steps are fused).
constexpr Index kBlockPoints = 1024;
constexpr std::int64_t kBlockDofs = std::int64_t{kDofsPerPoint} * kBlockPoints;
}  // namespace

StableStep stable_time_steps(const StaticProblem& problem, const ExplicitMasses& M,
                             int max_iterations, double tolerance, double accept_dt,
                             const ProgressFn& progress) {
  StableStep out;
  out.gershgorin = gershgorin_time_step(problem, M);
  const double w2_bound = 4.0 / (out.gershgorin * out.gershgorin);
  if (accept_dt > 0.0 && accept_dt <= out.gershgorin) {
    out.dt = out.gershgorin, out.omega2 = w2_bound, out.method = "Gershgorin";
    return out;
  }
  // Distributed runs: the owned DOFs (the first n_own) are iterated; the halo's come with each
  // residual. Sums run in the global DOF order (ordered_sums), so every process count takes the
  // same step, bit for bit.
  const std::int64_t n = problem.n_dofs(), n_own = problem.n_owned_dofs();
  const Index n_pts = problem.n_owned_points();
  // y = M x on free DOFs (the lumped inertia of explicit.hpp), K x = −r(x) with no loads.
  auto mass_times = [&](const std::vector<double>& x, std::vector<double>& y) {
    for (Index P = 0; P < n_pts; ++P) {
      const std::int64_t b = std::int64_t{kDofsPerPoint} * P;
      for (int k = 0; k < 3; ++k) y[b + k] = problem.fixed[b + k] ? 0.0 : M.mass[P] * x[b + k];
      const auto& I = M.inertia[P];
      for (int k = 0; k < 3; ++k)
        y[b + 3 + k] = problem.fixed[b + 3 + k]
                           ? 0.0
                           : I[3 * k] * x[b + 3] + I[3 * k + 1] * x[b + 4] + I[3 * k + 2] * x[b + 5];
    }
  };
  std::vector<double> v(n), v_prev(n, 0.0), w(n), r(n), r0(n), zero(n, 0.0), Mw(n), terms(n_own);
  // Σ over the owned DOFs of `terms`, in the global DOF order.
  auto ordered_sum = [&]() {
    double sum;
    problem.ordered_sums(terms, 1, &sum);
    return sum;
  };
  // The M-norm of x (free DOFs).
  auto m_norm = [&](const std::vector<double>& x) {
    mass_times(x, Mw);
    for (std::int64_t i = 0; i < n_own; ++i) terms[i] = x[i] * Mw[i];
    const double sum = ordered_sum();
    return sum > 0.0 && std::isfinite(sum) ? std::sqrt(sum) : 0.0;
  };
  // f(0) carries the thermal forces; K x = −(f(x) − f(0)) removes them.
  problem.residual(zero.data(), r0.data(), 0.0);
  for (std::int64_t i = 0; i < n_own; ++i)
    w[i] = problem.fixed[i] ? 0.0 : std::sin(1.0 + 0.7 * double(problem.global_dof(i)));
  // Lanczos on M⁻¹K in the M inner product (symmetric there), without reorthogonalisation: its
  // largest Ritz value approaches ω_max² from below, far faster than the power iteration's
  // Rayleigh quotient from the same start (whose Krylov space it contains).
  std::vector<double> alpha, beta;  // the tridiagonal T
  double lam = 0.0, beta_prev = 0.0;
  std::vector<double> lam_history;
  bool converged = false;
  int it = 0;
  double wn = m_norm(w);
  const auto t_start = std::chrono::steady_clock::now();
  auto last_report = t_start;
  if (wn > 0.0)
    for (; it < max_iterations; ++it) {
      if (progress && it >= 11) {
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_report).count() >= 2.0) {
          last_report = now;
          const double el = std::chrono::duration<double>(now - t_start).count();
          progress(fmt::format("explicit: stable step, Lanczos iteration {} (at most {}, {:.2g} "
                               "it/s): 2/ω = {:.6g} s, changing by {:.2e} over 10 iterations "
                               "(converged at {:.0e})",
                               it, max_iterations, it / el, 2.0 / std::sqrt(lam),
                               std::abs(lam - lam_history[it - 11]) / std::abs(lam), tolerance));
        }
      }
      for (std::int64_t i = 0; i < n_own; ++i) v[i] = w[i] / wn;
      problem.residual(v.data(), r.data(), 0.0);
      for (std::int64_t i = 0; i < n_own; ++i) {  // r = K v on free DOFs
        r[i] = problem.fixed[i] ? 0.0 : -(r[i] - r0[i]);
        terms[i] = v[i] * r[i];
      }
      const double a = ordered_sum();  // vᵀ K v = <M⁻¹K v, v>_M
      if (!std::isfinite(a)) break;
      for (Index P = 0; P < n_pts; ++P) inverse_mass(M, P, r.data(), w.data());
      for (std::int64_t i = 0; i < n_own; ++i)
        w[i] = problem.fixed[i] ? 0.0 : w[i] - (a * v[i] + beta_prev * v_prev[i]);
      alpha.push_back(a);
      wn = m_norm(w);
      // The largest eigenvalue of T (alpha, beta), beta the off-diagonal so far.
      const Index m = static_cast<Index>(alpha.size());
      Eigen::VectorXd diag = Eigen::Map<const Eigen::VectorXd>(alpha.data(), m);
      Eigen::VectorXd sub = m > 1 ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(beta.data(), m - 1))
                                  : Eigen::VectorXd();
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
      eig.computeFromTridiagonal(diag, sub, Eigen::EigenvaluesOnly);
      lam = eig.eigenvalues().maxCoeff();
      lam_history.push_back(lam);
      if (!std::isfinite(lam)) break;
      if (wn <= 1e-14 * std::abs(lam)) {  // an invariant subspace: T's values are exact
        converged = true;
        ++it;
        break;
      }
      if (it >= 19 && std::abs(lam - lam_history[it - 10]) <= tolerance * std::abs(lam)) {
        converged = true;
        ++it;
        break;
      }
      beta.push_back(wn);
      beta_prev = wn;
      std::swap(v_prev, v);
    }
  out.iterations = it;
  if (converged && lam > 0.0) out.power = 2.0 / std::sqrt(lam);
  // The Lanczos estimate approaches ω_max² from below; the bound is above it. A result above
  // the bound (cannot happen for a symmetric K) falls back to the bound.
  if (out.power > 0.0 && lam <= w2_bound * (1 + 1e-9)) {
    out.dt = out.power, out.omega2 = lam, out.method = "Lanczos";
  } else {
    out.dt = out.gershgorin, out.omega2 = w2_bound, out.method = "Gershgorin";
  }
  return out;
}

double stable_time_step(const StaticProblem& problem, const ExplicitMasses& M) {
  return stable_time_steps(problem, M).dt;
}

double temperature_factor(const TemperatureLoad& load, double t) {
  if (load.history.empty()) return 1.0;
  if (!load.step) return history_factor(load.history, t);
  double f = 0.0;
  for (const auto& [ti, fi] : load.history)
    if (ti <= t * (1 + 1e-12) + 1e-300) f = fi;
  return f;
}

void apply_temperatures(const std::vector<TemperatureLoad>& loads, double t,
                        std::vector<double>& T) {
  if (loads.empty()) return;
  T.assign(loads.front().dT.size(), 0.0);
  for (const auto& l : loads) {
    const double f = temperature_factor(l, t);
    for (std::size_t p = 0; p < T.size(); ++p) T[p] += f * l.dT[p];
  }
}

ExplicitState initial_explicit_state(const StaticProblem& problem, const std::vector<double>& q0,
                                     const std::vector<double>& v0) {
  const std::int64_t n = problem.n_dofs();
  if ((!q0.empty() && std::int64_t(q0.size()) != n) || (!v0.empty() && std::int64_t(v0.size()) != n))
    throw Error("solver", "internal: initial state of the wrong size");
  ExplicitState s;
  s.q = q0.empty() ? std::vector<double>(n, 0.0) : q0;
  s.v = v0.empty() ? std::vector<double>(n, 0.0) : v0;
  for (std::int64_t i = 0; i < n; ++i)
    if (problem.fixed[i]) s.v[i] = 0.0;
  s.intact = problem.model->bonds().intact;
  return s;
}

namespace {

struct Dynamics {
  const StaticProblem& pb;
  const ExplicitMasses& M;
  const std::vector<ContactPlane>& planes;
  std::vector<std::vector<double>> k_contact;  // per plane, per point [N/m]

  // r += contact forces at q (free translation DOFs only); returns the penalty energy.
  double contact(const double* q, double* r) const {
    double E = 0.0;
    const auto& x = pb.model->cloud().x;
    const Index n_pts = pb.n_owned_points();  // this process's share of E (summed by the caller)
    for (std::size_t c = 0; c < planes.size(); ++c) {
      const Vec3& p0 = planes[c].point;
      const Vec3& nn = planes[c].normal;
      const auto& k = k_contact[c];
      for (Index P = 0; P < n_pts; ++P) {  // serial: the energy sum is reproducible
        const double* u = q + std::int64_t{kDofsPerPoint} * P;
        const double g = (x[P][0] + u[0] - p0[0]) * nn[0] + (x[P][1] + u[1] - p0[1]) * nn[1] +
                         (x[P][2] + u[2] - p0[2]) * nn[2];
        if (g >= 0.0) continue;
        E += 0.5 * k[P] * g * g;
        if (!r) continue;
        for (int a = 0; a < 3; ++a)
          if (!pb.fixed[std::int64_t{kDofsPerPoint} * P + a])
            r[std::int64_t{kDofsPerPoint} * P + a] -= k[P] * g * nn[a];
      }
    }
    return E;
  }

  // a = M⁻¹ r on free DOFs (r from residual: zero on fixed DOFs).
  void accelerations(const double* r, double* a) const {
    const Index n_pts = pb.n_owned_points();
#pragma omp parallel for schedule(static)
    for (Index P = 0; P < n_pts; ++P) inverse_mass(M, P, r, a);
  }

  // The next step's first half kick and drift, done by the end of this one (finish_step) where
  // nothing reads this step's state: its external work per block and whether its q is finite.
  struct NextDrift {
    double c = 0.0, lam = 0.0, lam_next = 0.0;  // damping; the load factors of its two ends
    double* q = nullptr;
    double* work_blocks = nullptr;
    bool q_finite = true;
  };

  // The end of a step, one pass over the owned points after the internal (and contact) forces:
  // the residual's loads and fixed DOFs (StaticProblem::residual after internal_residual),
  // a = M⁻¹ r and the second half kick (end_kick; `loaded` false: f_ext is zero everywhere and
  // not read). Returns false where v is not finite. With `next`, the same pass goes on with the
  // next step's kick and drift (kick_drift), so that a and r are not stored and v and q are
  // streamed once per step instead of twice; v is then the next step's half-step velocity.
  bool finish_step(double lam, bool loaded, double dt, double damp, double* r, double* a, double* v,
                   NextDrift* next) const {
    NextDrift unused;  // not read unfused (a reference must not bind to null)
    return next ? finish_blocks<true>(lam, loaded, dt, damp, r, a, v, *next)
                : finish_blocks<false>(lam, loaded, dt, damp, r, a, v, unused);
  }

  template <bool Fused>
  bool finish_blocks(double lam, bool loaded, double dt, double damp, double* r, double* a,
                     double* v, NextDrift& next) const {
    const Index n_pts = pb.n_owned_points();
    const std::int64_t nb = (n_pts + kBlockPoints - 1) / kBlockPoints;
    const double* f_ext = pb.f_ext.data();
    const std::uint8_t* fixed = pb.fixed.data();
    std::uint64_t bad = 0, bad_q = 0;
#pragma omp parallel for schedule(static) reduction(| : bad, bad_q)
    for (std::int64_t blk = 0; blk < nb; ++blk) {
      double w = 0.0;
      const Index p1 = std::min<Index>(n_pts, Index(blk + 1) * kBlockPoints);
      for (Index P = Index(blk) * kBlockPoints; P < p1; ++P) {
        const std::int64_t b = std::int64_t{kDofsPerPoint} * P;
        double rr[kDofsPerPoint], aa[kDofsPerPoint];
        for (int k = 0; k < kDofsPerPoint; ++k)
          rr[k] = fixed[b + k] ? 0.0 : loaded ? r[b + k] + lam * f_ext[b + k] : r[b + k];
        inverse_mass_of(M, P, rr, aa);
        for (int k = 0; k < kDofsPerPoint; ++k) {
          const std::int64_t i = b + k;
          double vi = end_kick(fixed[i], dt, damp, aa[k], v[i]);
          bad |= not_finite(vi);
          if constexpr (Fused) {
            const double dq = kick_drift(fixed[i], dt, next.c, aa[k], vi, next.q[i]);
            if (loaded) w += 0.5 * (next.lam + next.lam_next) * f_ext[i] * dq;
            bad_q |= not_finite(next.q[i]);
          } else {
            r[i] = rr[k], a[i] = aa[k];
          }
          v[i] = vi;
        }
      }
      if constexpr (Fused) next.work_blocks[blk] = w;
    }
    if constexpr (Fused) next.q_finite = bad_q == 0;
    return bad == 0;
  }

  double kinetic(const std::vector<double>& v) const {
    double T = 0.0;  // serial: reproducible (this process's share)
    const Index n_pts = pb.n_owned_points();
    for (Index P = 0; P < n_pts; ++P) {
      const double* w = &v[std::int64_t{kDofsPerPoint} * P];
      const auto& I = M.inertia[P];
      double t = M.mass[P] * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) t += w[3 + r] * I[3 * r + c] * w[3 + c];
      T += 0.5 * t;
    }
    return T;
  }
};

}  // namespace

SolveResult solve_explicit(const StaticProblem& problem, ShellModel& model,
                           const ExplicitSettings& settings, ExplicitState& st,
                           const ExplicitCallbacks& cb) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  if (problem.model != &model) throw Error("solver", "internal: explicit model mismatch");
  if (!(settings.end_time > 0.0)) throw Error("solver.end_time", "must be positive");
  if (!(settings.safety > 0.0 && settings.safety <= 1.0))
    throw Error("solver.safety", "must be in (0, 1]");
  if (settings.damping < 0.0) throw Error("solver.damping", "must not be negative");
  const std::int64_t n = problem.n_dofs();
  if (std::int64_t(st.q.size()) != n || std::int64_t(st.v.size()) != n ||
      st.intact.size() != model.bonds().intact.size())
    throw Error("solver", "explicit: the state does not fit the model (sizes differ)");
  model.bonds().intact = st.intact;

  const ExplicitMasses M = explicit_masses(problem);
  if (!settings.temperature.empty())
    for (const auto& l : settings.temperature)
      if (std::int64_t(l.dT.size()) != model.n_points())
        throw Error("temperature", "internal: a temperature field of the wrong size");
  // A user step at or below the Gershgorin bound (a guaranteed lower bound of the stable limit)
  // needs no eigenvalue iteration, unless a contact spring takes its stiffness from ω_max.
  bool auto_contact = false;
  for (const auto& pl : settings.contact) auto_contact |= !(pl.stiffness > 0.0);
  const StableStep est =
      stable_time_steps(problem, M, 1000, 1e-5, auto_contact ? 0.0 : settings.dt, cb.progress);
  // Contact springs: k per point, and their share of ω_max² (Weyl: ω² ≤ ω_K² + max k/m).
  Dynamics dyn{problem, M, settings.contact, {}};
  double w2_contact = 0.0;
  for (const auto& pl : settings.contact) {
    if (!(std::abs(pl.normal.norm() - 1.0) < 1e-9))
      throw Error("contact", "internal: the plane normal is not a unit vector");
    std::vector<double> k(model.n_points(), 0.0);
    double w2 = 0.0;
    for (Index P = 0; P < model.n_points(); ++P) {
      if (!(M.mass[P] > 0.0)) continue;
      k[P] = pl.stiffness > 0.0 ? pl.stiffness : pl.stiffness_factor * M.mass[P] * est.omega2;
      if (P < problem.n_owned_points()) w2 = std::max(w2, k[P] / M.mass[P]);
    }
    w2_contact += problem.max(w2);
    dyn.k_contact.push_back(std::move(k));
  }
  const double dt_crit = 2.0 / std::sqrt(est.omega2 + w2_contact);
  const double dt_auto = settings.safety * dt_crit;
  // A restart keeps the step it was started with (the estimate depends on the bond states).
  double dt = settings.dt > 0.0 ? settings.dt : st.step > 0 ? st.dt : dt_auto;
  if (settings.dt > 0.0 && settings.dt > dt_crit && !settings.allow_unstable_dt)
    throw Error::collective(
        "solver.dt", fmt::format("time step {:.6g} s exceeds the stable estimate {:.6g} s "
                                 "(2/ω_max, {}); use at most that, leave dt "
                                 "out for {:.6g} s (safety {}), or set "
                                 "solver.allow_unstable_dt: true",
                                 settings.dt, dt_crit, est.method, dt_auto, settings.safety));
  if (st.step > 0 && st.dt != dt)
    throw Error("solver.dt", fmt::format("the restart was written with dt = {:.17g} s, this run "
                                         "would use {:.17g} s; a restart continues with the same "
                                         "step",
                                         st.dt, dt));
  st.dt = dt;
  const double steps = std::ceil(settings.end_time / dt - 1e-9);
  if (!(steps <= kMaxExplicitSteps))
    throw Error("solver.end_time",
                fmt::format("{:.4g} s takes {:.3g} steps of dt = {:.4g} s, more than the {:.0e} "
                            "allowed: shorten end_time (or check its units)",
                            settings.end_time, steps, dt, kMaxExplicitSteps));
  const long n_steps = explicit_step_count(settings.end_time, dt);
  if (cb.progress)
    cb.progress(fmt::format("explicit: stable step 2/ω_max: Lanczos {} ({} iterations), "
                            "Gershgorin bound {:.4g} s{}; using dt = {:.4g} s ({}), {} steps to "
                            "t = {:.4g} s{}",
                            est.power > 0.0      ? fmt::format("{:.4g} s", est.power)
                            : est.iterations > 0 ? std::string("did not converge")
                                                 : std::string("skipped (dt below the bound)"),
                            est.iterations, est.gershgorin,
                            settings.contact.empty()
                                ? std::string()
                                : fmt::format("; with contact springs {:.4g} s", dt_crit),
                            dt,
                            settings.dt > 0.0 ? "user" : fmt::format("safety {}", settings.safety),
                            n_steps, n_steps * dt,
                            st.step > 0 ? fmt::format(", restarting at step {}", st.step) : ""));

  bool breaking = false;
  for (const auto& m : model.cloud().materials) breaking |= m.Gc > 0.0;
  const double c = settings.damping;
  std::vector<double>& q = st.q;
  std::vector<double>& v = st.v;
  std::vector<double> r(n), a(n);
  // Distributed runs advance their owned DOFs (the first n_own); halo DOFs are copies.
  const std::int64_t n_own = problem.n_owned_dofs();

  auto lam_at = [&](double t) { return history_factor(settings.history, t); };
  std::vector<std::int64_t> fixed_dofs;
  for (std::int64_t i = 0; i < n; ++i)
    if (problem.fixed[i]) fixed_dofs.push_back(i);
  auto apply_prescribed = [&](double lam) {
    for (std::int64_t i : fixed_dofs) q[i] = lam * problem.prescribed[i];
    problem.expand(q.data());
  };
  // The first half kick and drift (kick_drift) on the owned DOFs, and the external work of the
  // step, per block (kBlockPoints) and then over the blocks in order. Without external forces
  // (f_ext zero everywhere) f_ext is not read. `q_finite` is set false where a new q is not
  // finite. finish_step does the same, fused, where a step's state is not read.
  std::vector<double> work_blocks((n_own + kBlockDofs - 1) / kBlockDofs);
  const bool loaded =
      std::any_of(problem.f_ext.begin(), problem.f_ext.end(), [](double f) { return f != 0.0; });
  auto sum_work = [&]() {
    double dW = 0.0;
    for (double w : work_blocks) dW += w;
    return dW;
  };
  auto drift = [&](double dt, double lam, double lam_new, bool& q_finite) {
    const std::int64_t nb = static_cast<std::int64_t>(work_blocks.size());
    const std::uint8_t* fixed = problem.fixed.data();
    bool finite = true;
#pragma omp parallel for schedule(static) reduction(&& : finite)
    for (std::int64_t blk = 0; blk < nb; ++blk) {
      double w = 0.0;
      std::uint64_t bad = 0;  // 1 where a q is Inf or NaN (all exponent bits set)
      const std::int64_t i0 = blk * kBlockDofs, i1 = std::min(n_own, (blk + 1) * kBlockDofs);
      for (std::int64_t i = i0; i < i1; ++i) {
        const double dq = kick_drift(fixed[i], dt, c, a[i], v[i], q[i]);
        if (loaded) w += 0.5 * (lam + lam_new) * problem.f_ext[i] * dq;
        bad |= not_finite(q[i]);
      }
      work_blocks[blk] = w;
      finite = finite && bad == 0;
    }
    q_finite = finite;
    return sum_work();
  };
  auto energy_row = [&]() {
    EnergyRow e;
    e.step = st.step;
    e.time = st.time;
    e.kinetic = problem.sum(dyn.kinetic(v));
    e.strain = problem.strain_energy(q.data());
    e.contact = problem.sum(dyn.contact(q.data(), nullptr));
    e.external_work = st.external_work;
    if (!problem.support_names.empty())  // q is expanded and its halo fresh (after residual())
      for (const auto& rc : compute_reactions(problem, q.data(), lam_at(st.time))) {
        e.reactions.insert(e.reactions.end(), rc.force.begin(), rc.force.end());
        e.reactions.insert(e.reactions.end(), rc.moment.begin(), rc.moment.end());
      }
    st.energy.push_back(e);
  };
  // Outputs and energy rows on the regular schedule, plus the last step of every run. A run
  // that stops early (a shorter end_time) and is then restarted drops that extra last row, so
  // the continued run's files equal those of an uninterrupted one.
  auto regular_output_at = [&](long step, double time) {
    if (settings.output_every > 0) return step % settings.output_every == 0;
    if (settings.output_interval > 0.0) return time >= st.next_output_time * (1 - 1e-12);
    return step == 0;
  };
  auto regular_energy_at = [&](long step, double time) {
    if (settings.energy_every > 0) return step % settings.energy_every == 0;
    return regular_output_at(step, time);
  };
  auto regular_output = [&]() { return regular_output_at(st.step, st.time); };
  auto regular_energy = [&]() { return regular_energy_at(st.step, st.time); };
  auto checkpoint_at = [&](long step) {
    return settings.checkpoint_every > 0 && step % settings.checkpoint_every == 0 && cb.checkpoint;
  };
  // Whether anything reads the state (q, v) at the end of `step`: energy rows, outputs,
  // checkpoints, the step callback (where it does not say), the last step. Elsewhere the end of
  // the step and the next one's drift are one pass (finish_step with NextDrift).
  auto observed = [&](long step, double time) {
    return step >= n_steps || regular_energy_at(step, time) || regular_output_at(step, time) ||
           checkpoint_at(step) || (cb.step && (!cb.reads_step || cb.reads_step(step, time)));
  };
  auto output = [&]() {
    if (settings.output_every <= 0 && settings.output_interval > 0.0 && regular_output())
      while (st.next_output_time <= st.time * (1 + 1e-12)) st.next_output_time += settings.output_interval;
    st.output_steps.push_back(st.step);
    if (cb.output) cb.output(st);
  };
  if (st.step > 0) {
    if (!regular_energy() && !st.energy.empty() && st.energy.back().step == st.step)
      st.energy.pop_back();
    if (!regular_output() && !st.output_steps.empty() && st.output_steps.back() == st.step)
      st.output_steps.pop_back();
  }

  auto set_temperature = [&](double t) {
    apply_temperatures(settings.temperature, t, model.cloud().temperature);
  };
  double lam = lam_at(st.time);
  set_temperature(st.time);
  if (st.step == 0) {
    st.time = 0.0;
    apply_prescribed(lam);
    if (breaking) {
      problem.exchange(q.data());
      model.break_overstressed_bonds(q.data());
    }
  }
  problem.residual(q.data(), r.data(), lam);
  dyn.contact(q.data(), r.data());
  dyn.accelerations(r.data(), a.data());
  if (st.step == 0) {
    energy_row();
    output();
    if (cb.step) cb.step(st);
  }

  auto last_report = Clock::now();
  const auto t_loop = last_report;  // the steps' rate, for the progress lines' ETA
  const long first_step = st.step;
  double broken_total = 0;  // directed bonds, all processes
  for (auto s : model.bonds().intact) broken_total += s == 0;
  broken_total = problem.sum(broken_total);
  Dynamics::NextDrift next;  // the fused pass's results, for the step after it
  bool drifted = false;      // this step's kick and drift were done by the previous step's end
  const Comm::Traffic traffic0 = Comm::traffic();
  while (st.step < n_steps) {
    const long step = st.step + 1;
    const double t_new = step * dt;
    const double lam_new = lam_at(t_new);
    bool q_finite = true;
    double dW;
    if (drifted)
      dW = sum_work(), q_finite = next.q_finite;
    else
      dW = drift(dt, lam, lam_new, q_finite);
    apply_prescribed(lam_new);
    set_temperature(t_new);
    double new_broken = 0.0;
    if (breaking) {
      problem.exchange(q.data());
      new_broken = double(model.break_overstressed_bonds(q.data()));
    }
    const double damp = 1.0 / (1.0 + 0.5 * c * dt);
    // The forces (breaking exchanged the halo already), contact, then one pass over the points.
    problem.internal_residual(q.data(), r.data(), breaking);
    dyn.contact(q.data(), r.data());
    drifted = !observed(step, t_new);
    if (drifted) next = {c, lam_new, lam_at((step + 1) * dt), q.data(), work_blocks.data(), true};
    const bool finite = dyn.finish_step(lam_new, loaded, dt, damp, r.data(), a.data(), v.data(),
                                        drifted ? &next : nullptr) &&
                        q_finite;
    double step_sums[3] = {dW, finite ? 0.0 : 1.0, new_broken};  // one reduction per step
    problem.sum(step_sums, 3);
    dW = step_sums[0];
    broken_total += step_sums[2];
    if (step_sums[1] > 0.0)
      throw Error::collective(
          "solver", fmt::format("explicit: NaN or Inf in the state at step {} (t = {:.6g} "
                                "s, dt = {:.6g} s); the time step may be unstable or the "
                                "loads unbounded",
                                step, t_new, dt));
    st.step = step;
    st.time = t_new;
    st.external_work += dW;
    lam = lam_new;
    if (regular_energy() || step == n_steps) energy_row();
    if (regular_output() || step == n_steps) {
      st.intact = model.bonds().intact;
      output();
    }
    if (cb.step) cb.step(st);
    if (checkpoint_at(step)) {
      st.intact = model.bonds().intact;
      cb.checkpoint(st);
    }
    if (cb.progress && settings.progress_interval_s > 0.0) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_report).count() >= settings.progress_interval_s) {
        last_report = now;
        cb.progress(fmt::format("explicit: step {}/{}  t = {:.4g} s  broken bonds {}  ({})", step,
                                n_steps, t_new, broken_total,
                                progress_text(double(step), double(n_steps),
                                              double(step - first_step),
                                              std::chrono::duration<double>(now - t_loop).count(),
                                              "steps")));
      }
    }
  }
  if (problem.partition && cb.progress && st.step > first_step) {  // docs/cluster.md
    const Comm::Traffic t = Comm::traffic();
    const double k = 1.0 / double(st.step - first_step);
    cb.progress(fmt::format(
        "explicit: communication per step of rank 0 ({} owned + {} halo points): {:.2f} exchange "
        "rounds, {:.2f} messages, {:.1f} kB sent, {:.2f} reductions",
        problem.partition->n_owned, model.n_points() - problem.partition->n_owned,
        k * double(t.exchanges - traffic0.exchanges), k * double(t.messages - traffic0.messages),
        k * double(t.bytes - traffic0.bytes) / 1e3,
        k * double(t.reductions - traffic0.reductions)));
  }
  st.intact = model.bonds().intact;
  SolveResult res;
  res.solver = "explicit";
  res.iterations = st.step;
  res.q = q;
  res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace pdshell
