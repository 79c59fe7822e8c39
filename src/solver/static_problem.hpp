// What a solver sees: internal forces f_int(q) (the kernel), external nodal loads, constraints.
// ADR, implicit and explicit solvers share this one interface.
#pragma once
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "model/shell_model.hpp"
#include "parallel/partition.hpp"
#include "solver/solver_kind.hpp"

namespace pdshell {

// Loads and prescribed values of one case entry with its own `history` (quasi-static runs): at
// time t they act as f · λ(t) and prescribed · λ(t), on top of the solver history's share.
struct LoadChannel {
  std::string where;                               // the case entry, for messages
  std::vector<std::pair<double, double>> history;  // (time, factor)
  std::vector<double> f_ext, prescribed;           // dense, size n_dofs, zero elsewhere
};

struct StaticProblem {
  const ShellModel* model = nullptr;
  std::vector<double> f_ext;            // nodal external forces/moments [N, N·m], size n_dofs
  std::vector<std::uint8_t> fixed;      // 1: DOF prescribed
  std::vector<double> prescribed;       // value of fixed DOFs (others ignored)
  std::vector<LoadChannel> channels;    // entries with their own history (quasi-static only)
  // Supports, for their reactions (solver/reactions.hpp): names, and per DOF (6 per point) the
  // index of the support that fixes it (−1: none; empty: no groups).
  std::vector<std::string> support_names;
  std::vector<int> support_of;
  // Mirrored layer points (model->cloud().ghosts): q_ghost = sign ∘ q_partner. Their DOFs are
  // marked fixed (not unknowns); the residual folds their forces onto the partners
  // (f_p += sign ∘ f_g), so the reduced problem is the energy minimum over the material DOFs.
  const std::vector<Ghost>& ghosts() const { return model->cloud().ghosts; }

  // Distributed runs (parallel/partition.hpp): this process's share; the model and the arrays
  // above are then those of its local cloud (owned points first, then the halo). nullptr: one
  // process holds everything, and the helpers below are the serial loops.
  const Partition* partition = nullptr;

  std::int64_t n_dofs() const { return model->n_dofs(); }
  // The DOFs this process advances: its owned points' (the first ones); all when serial.
  std::int64_t n_owned_dofs() const {
    return partition ? std::int64_t{kDofsPerPoint} * partition->n_owned : n_dofs();
  }
  Index n_owned_points() const { return partition ? partition->n_owned : model->n_points(); }
  // Global index of local DOF i.
  std::int64_t global_dof(std::int64_t i) const {
    return partition ? std::int64_t{kDofsPerPoint} * partition->global_point[i / kDofsPerPoint] +
                           i % kDofsPerPoint
                     : i;
  }
  // Sums and maxima over the processes (the value itself when serial).
  double sum(double v) const { return partition ? partition->comm.sum(v) : v; }
  void sum(double* v, int n) const {
    if (partition) partition->comm.sum(v, n);
  }
  double max(double v) const { return partition ? partition->comm.max(v) : v; }
  // Σ over the owned DOFs of all processes in the global DOF order (the serial loop's sum, bit
  // for bit, whatever the number of processes).
  // k sums at once: terms[k·i + s] is DOF i's term of sum s; out[s] the results.
  void ordered_sums(const std::vector<double>& terms, int k, double* out) const;
  // Halo DOFs of q from their owners (no-op when serial).
  void exchange(double* q) const {
    if (partition) partition->exchange_points(q, kDofsPerPoint);
  }
  // Total strain energy U of the whole structure [J] (q expanded; its halo is refreshed).
  double strain_energy(double* q) const;
  // Gershgorin rows Σ_j |K_ij| (model/stiffness.hpp) of the structure, with the rows of halo
  // points added to their owners' and mirrored rows to their partners' (a bound of Tᵀ K T).
  std::vector<double> row_abs_sums() const;
  // q with the prescribed values on fixed DOFs and zeros elsewhere.
  std::vector<double> initial_state() const;
  // Sets the ghost DOFs of q from their partners.
  void expand(double* q) const;
  // r = f_int(q) + load_factor · f_ext on free DOFs, 0 on fixed ones; expands q first (and
  // refreshes its halo).
  void residual(double* q, double* r, double load_factor = 1.0) const;
  // The first part of residual(): internal forces with the ghost forces folded onto their
  // partners, before the loads are added and fixed DOFs zeroed (for callers that fuse that pass
  // with their own; see the explicit solver). `halo_fresh`: q is expanded and its halo already
  // exchanged since it last changed (the halo exchange is skipped).
  void internal_residual(double* q, double* r, bool halo_fresh = false) const;
  // L2 norm over free DOFs (owned ones, all processes).
  double norm_free(const double* r) const;
};

constexpr double kAdrDefaultTolerance = 1e-6;       // solver.tolerance left out, ADR
constexpr double kImplicitDefaultTolerance = 1e-8;  // solver.tolerance left out, implicit
// A quasi-static step's implicit solve: each round re-solves after a few bonds broke; 1e-6 of
// the cold-start residual decides the overstressed bonds as well as 1e-8 (the energy release
// rates then agree to ~1e-5) for about half the GMRES iterations.
constexpr double kStepDefaultTolerance = 1e-6;
// ... and the re-solve after bonds broke reduces their out-of-balance forces by this factor
// (SolverSettings::guess_tolerance).
constexpr double kBreakResolveTolerance = 1e-4;

// The settings every solver kind has (the `solver` section's common keys). The members'
// initialisers are the defaults; `read` takes them from there, so a default lives in one place.
struct SolverSettings {
  SolverKind type = SolverKind::implicit;
  double tolerance = 0.0;           // relative residual ||r|| / ||r(q0)||; 0: the solver's
                                    // default (tolerance_for)
  long max_iterations = 0;          // 0: the solver's default (max_iterations_for)
  int gmres_restart = 60;
  // Implicit preconditioner: bonds up to this many spacings (0: the whole family).
  // 1.5 keeps the 8 nearest neighbours: ~17x fewer factorisation flops than the full family
  // for ~4x more GMRES iterations (measured on §7.1 at 150x150), a net gain.
  double preconditioner_radius = 1.5;
  // Implicit preconditioner kind: `factor` = CHOLMOD of that matrix (one process), one-level
  // additive Schwarz with CHOLMOD subdomains (several); `multigrid` = PETSc's smoothed
  // aggregation (GAMG) on it, with the rigid-body motions as its near null space, on any number
  // of processes (pdshell_mpi with PETSc only); `automatic`: factor on one process, multigrid on
  // several.
  enum class Preconditioner { automatic, factor, multigrid };
  Preconditioner preconditioner = Preconditioner::automatic;
  // Whether a solve with `n_processes` uses multigrid.
  bool multigrid(int n_processes) const {
    return preconditioner == Preconditioner::multigrid ||
           (preconditioner == Preconditioner::automatic && n_processes > 1);
  }
  double progress_interval_s = 2.0; // 0 disables progress output
  // Distributed implicit solves (PETSc, solver/implicit_petsc.hpp): extra PETSc options.
  std::string petsc_options;
  // Set by the quasi-static solver for its equilibrium solves (not a key).
  bool equilibrium_step = false;
  // Set by the quasi-static solver for the re-solve after bonds broke (not a key; 0: off): the
  // implicit solve then also reduces the warm start's residual, the broken bonds' out-of-balance
  // forces, by this factor. The cold start's residual alone is no scale for them under
  // displacement control: a prescribed edge displacement makes it ~stiffness × displacement,
  // and 1e-6 of it can exceed the forces of the bonds that broke, so the re-solve would stop at
  // once and the crack would advance without equilibrium.
  double guess_tolerance = 0.0;

  // The tolerance and iteration limit that `solver` (implicit or adr) applies: the given ones,
  // or where they are 0 the defaults (ADR 1e-6 and 10⁶ iterations; implicit 1e-8, a
  // quasi-static step's 1e-6, and 2000 GMRES iterations). The one place of these defaults.
  double tolerance_for(SolverKind solver) const;
  long max_iterations_for(SolverKind solver) const;
  // Reads the common keys of a solver section (read_solver_section reads `type` and the kind's
  // own keys first).
  void read(YamlMap& solver);
};

struct SolveResult {
  std::string solver;
  long iterations = 0;
  double residual = 0.0;            // final relative residual
  double wall_s = 0.0;
  double setup_s = 0.0;             // implicit: assembly + factorisation
  std::vector<double> q;
  std::string stop_reason;          // quasi-static: why the history ended early ("" if it did not)
};

using ProgressFn = std::function<void(const std::string&)>;

// Piecewise-linear load history factor λ(t) of (time, factor) points with increasing times;
// constant beyond the ends, 1 for an empty history.
double history_factor(const std::vector<std::pair<double, double>>& history, double t);

// A support's reaction (solver/reactions.hpp): the force and moment it exerts on the structure.
struct Reaction {
  std::string name;
  std::array<double, 3> force{};   // [N], global axes
  std::array<double, 3> moment{};  // about the global origin [N m]
};

// A plain static solve with settings.type (implicit or adr: solver/implicit.hpp, solver/adr.hpp).
SolveResult solve_static(const StaticProblem& problem, const SolverSettings& settings,
                         const ProgressFn& progress);

}  // namespace pdshell
