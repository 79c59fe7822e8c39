// Explicit dynamics (docs/model.md §9): velocity Verlet on the force kernel with the real lumped
// masses and rotary inertias of docs/model.md §4, an automatic stable time step, optional
// mass-proportional damping, time-dependent loads and bond breaking per step.
//
// Equations of motion (docs/model.md §4, Eq. 36–37) summed over a point's owners, in global axes:
//   m ü = f_t,   I r̈ = f_r,   m = Σ ρ A h,
//   I = Σ ρ A h [ (h²/12) (1 − n nᵀ) + (A/6) n nᵀ ]   (rx, ry: ρ h³/12; rz: ρ h Izz, Izz = A²/6,
//                                                    the seed's Δx⁴/6 for a square cell)
// Step (damping c [1/s], semi-implicit so that it never destabilises):
//   v½ = v + ½Δt (a − c v),  q ← q + Δt v½,  break bonds at q,  a = M⁻¹ f(q, t),
//   v  = (v½ + ½Δt a) / (1 + ½ c Δt).
// Stable step: Δt_crit = 2 / ω_max. ω_max² is the largest eigenvalue of M⁻¹K, estimated by power
// iteration with the kernel as the operator (it is linear: K x = −(f(x) − f(0))) and the
// Rayleigh quotient xᵀK x / xᵀM x in the M inner product; the Gershgorin bound ω² ≤ max_P S_P/m_P
// (bond-stiffness row sums S of model/stiffness.hpp, a point's three translation rows over m and
// its three rotation rows over the smallest eigenvalue of I) is an upper check and the fallback.
// Contact springs k_P add ω² ≤ max_P k_P/m_P (Weyl: both operators are positive semi-definite).
// Δt = safety·Δt_crit.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "solver/static_problem.hpp"

namespace pdshell {

class YamlMap;

// A prescribed temperature change ΔT(x, t) = factor(t) · dT[point], uniform through the
// thickness and coupled one way (the kernel's thermal terms, docs/model.md §3). Several add up.
struct TemperatureLoad {
  std::vector<double> dT;                           // per point [K]
  std::vector<std::pair<double, double>> history;   // (time [s], factor); empty: factor 1
  bool step = false;  // piecewise constant: the factor of the last history time ≤ t (0 before)
};
double temperature_factor(const TemperatureLoad& load, double t);
// T[p] = Σ_e factor_e(t) dT_e[p] (T resized to the points).
void apply_temperatures(const std::vector<TemperatureLoad>& loads, double t, std::vector<double>& T);

// A rigid plane (the ground): a penalty spring pushes every point with a negative gap
// g = (x + u − point)·normal back, f = −k g normal (no friction, no adhesion); energy ½ k g².
struct ContactPlane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit, pointing to the side where the structure is
  double stiffness = 0.0;       // k per point [N/m]; 0: κ m_P ω_K² (ω_K: the structure's ω_max)
  double stiffness_factor = 0.01;  // κ: the contact frequency √κ ω_K is a tenth of ω_K, so a
                                   // contact lasts ~20 steps (Verlet stays accurate)
  void read(YamlMap& contact);     // one entry of the case's `contact` list (finished)
};

struct ExplicitSettings {
  double end_time = 0.0;          // [s]
  double dt = 0.0;                // [s]; 0: safety × the stable estimate
  double safety = 0.8;            // fraction of the stable estimate used by the automatic step
  bool allow_unstable_dt = false; // accept a user dt above the stable estimate
  double damping = 0.0;           // mass-proportional damping coefficient c [1/s]
  long output_every = 0;          // steps between outputs (0: use output_interval)
  double output_interval = 0.0;   // [s] between outputs (0 and output_every 0: only the ends)
  long energy_every = 0;          // steps between energy rows (0: at the outputs)
  long checkpoint_every = 0;      // steps between checkpoints (0: none)
  // Load factor λ(t) on f_ext and on the prescribed values: piecewise linear (time [s], factor),
  // constant beyond its ends. Empty: λ = 1.
  std::vector<std::pair<double, double>> history;
  double progress_interval_s = 2.0;
  // Time-dependent temperatures: when not empty, the solver sets the model's temperatures from
  // these at every step (t = 0 included); empty: they stay as the case set them.
  std::vector<TemperatureLoad> temperature;
  std::vector<ContactPlane> contact;
  // The explicit keys of a solver section (the temperatures and contact planes come from the
  // case's own sections).
  void read(YamlMap& solver);
};

// Lumped inertia per point (docs/model.md §4), summed over its owners.
struct ExplicitMasses {
  std::vector<double> mass;                    // [kg], per point
  std::vector<std::array<double, 9>> inertia;  // rotary inertia tensor, global axes [kg m²]
  std::vector<double> inertia_min;             // smallest eigenvalue of `inertia`
  // A point's inverse mass: 1/mass on each free translation DOF (0 on fixed ones and where the
  // mass is 0), and the inverse of the inertia restricted to its free rotation DOFs (zero rows
  // and columns for fixed ones), row-major.
  struct Inverse {
    double mass[3];
    double inertia[9];
  };
  // Point P's is inverse[inverse_of[P]]: the distinct records once each (a regular grid has a
  // handful), so that the explicit update streams 4 bytes per point for them instead of 96.
  std::vector<Inverse> inverse;
  std::vector<std::uint32_t> inverse_of;
};

ExplicitMasses explicit_masses(const StaticProblem& problem);

// The stable-step estimates of the structure (contact excluded); no safety factor. [s]
struct StableStep {
  double gershgorin = 0.0;  // 2/ω from the Gershgorin bound (a lower bound of the true limit)
  double power = 0.0;       // 2/ω from the Lanczos iteration (0: did not converge)
  int iterations = 0;       // Lanczos iterations used (one force evaluation each)
  double omega2 = 0.0;      // the ω_max² behind `dt`
  double dt = 0.0;          // power when it converged and is not below the bound, else gershgorin
  std::string method;       // "Lanczos" or "Gershgorin"
};
// ω_max² of M⁻¹K by the Lanczos iteration in the M inner product (the largest Ritz value, a
// lower bound that converges far faster than a power iteration's Rayleigh quotient): at most
// `max_iterations`, stopping when the estimate changes by less than `tolerance` (relative) over
// 10 iterations. Deterministic (sums in the global DOF order, fixed start). `accept_dt` > 0 at or
// below the Gershgorin bound: that step is safe already, so the iteration is skipped
// (iterations 0, method "Gershgorin").
// `progress` (optional) gets a line every 2 s of a long iteration.
StableStep stable_time_steps(const StaticProblem& problem, const ExplicitMasses& masses,
                             int max_iterations = 1000, double tolerance = 1e-5,
                             double accept_dt = 0.0, const ProgressFn& progress = nullptr);
// Δt_crit = stable_time_steps(...).dt. [s]
double stable_time_step(const StaticProblem& problem, const ExplicitMasses& masses);
// Δt_crit from the Gershgorin bound alone. [s]
double gershgorin_time_step(const StaticProblem& problem, const ExplicitMasses& masses);

struct EnergyRow {
  long step = 0;
  double time = 0.0, kinetic = 0.0, strain = 0.0, external_work = 0.0;
  double contact = 0.0;  // penalty energy of the contact planes [J]
  // The supports' reactions (solver/reactions.hpp, static form: no inertia): Fx, Fy, Fz, Mx, My,
  // Mz per support, in compute_reactions' order; empty without supports.
  std::vector<double> reactions;
  double total() const { return kinetic + strain + contact - external_work; }
};

// Everything a run needs to continue bit for bit (the checkpoint's content).
// The most steps one explicit run may take (solver.end_time / dt): 1e10 steps of even a tiny
// model run for days.
constexpr double kMaxExplicitSteps = 1e10;
// The number of steps to t = end_time with step dt (as solve_explicit counts them).
inline long explicit_step_count(double end_time, double dt) {
  return static_cast<long>(std::ceil(end_time / dt - 1e-9));
}

struct ExplicitState {
  long step = 0;
  double dt = 0.0;
  double time = 0.0;                   // step · dt
  double external_work = 0.0;          // ∫ λ f_ext · dq over the free DOFs [J]
  std::vector<double> q, v;            // size n_dofs
  std::vector<std::uint8_t> intact;    // bond states
  std::vector<EnergyRow> energy;       // rows so far
  std::vector<long> output_steps;      // steps at which outputs were written so far
  double next_output_time = 0.0;       // with output_interval
};

// The state at t = 0: q = prescribed · λ(0) on fixed DOFs (0 elsewhere, or `q0` when given),
// v = `v0` (zeros when empty; fixed DOFs get 0), the model's current bond states.
ExplicitState initial_explicit_state(const StaticProblem& problem,
                                     const std::vector<double>& q0 = {},
                                     const std::vector<double>& v0 = {});

struct ExplicitCallbacks {
  std::function<void(const ExplicitState&)> output;      // at step 0, every output, the last step
  std::function<void(const ExplicitState&)> checkpoint;  // every checkpoint_every steps
  // After every step (and at step 0 of a fresh run), with q and v of that step; st.intact is
  // not refreshed (read the model's bonds).
  std::function<void(const ExplicitState&)> step;
  // Where `step` is set: whether it reads the state at the end of step `step` (time `time`).
  // Unset: at every step. Steps whose state nothing reads run the end of the step and the next
  // one's drift as one pass over the DOFs (the same bits, less memory traffic).
  std::function<bool(long step, double time)> reads_step;
  ProgressFn progress;
};

// Runs from `state` (initial or restored) to end_time; `model` is the problem's model (its bond
// states are set from the state and change). Returns the final state in res.q; `state` is left
// at the last step. Throws pdshell::Error("solver.dt", ...) for a user dt above the stable one
// (unless allow_unstable_dt), and Error("solver", ...) naming the step when the state becomes
// NaN or Inf.
SolveResult solve_explicit(const StaticProblem& problem, ShellModel& model,
                           const ExplicitSettings& settings, ExplicitState& state,
                           const ExplicitCallbacks& callbacks = {});

}  // namespace pdshell
