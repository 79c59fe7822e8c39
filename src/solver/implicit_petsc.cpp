// Distributed implicit static solve through PETSc: see solver/implicit_petsc.hpp.
#include "solver/implicit_petsc.hpp"

#include <petscksp.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "model/stiffness.hpp"

namespace pdshell {

namespace {

// PETSc calls return an error code; a failure becomes a pdshell::Error naming the call.
void check(PetscErrorCode ierr, const char* call) {
  if (ierr) {
    const char* text = nullptr;
    PetscErrorMessage(ierr, &text, nullptr);
    throw Error("solver", fmt::format("PETSc {} failed: {}", call, text ? text : "(no message)"));
  }
}

// The shell matrix's product on the free owned DOFs: the kernel is affine in q, so
// K x = −(f_int(q0 + x) − f_int(q0)) = −(f_int(x) − f_int(0)) with x zero on fixed DOFs. The
// second form subtracts no loads: f_int(0) is zero without thermal forces, and the product of
// a small x keeps its relative precision (−(r(q0 + x) − r(q0)) loses ε ||f_ext|| / ||K x||, which
// left the true residual above the tolerance that GMRES's estimate had reached).
struct KernelOperator {
  const StaticProblem* problem = nullptr;
  std::vector<std::int64_t> free_dofs;  // local DOF of unknown a
  // Multigrid: the fixed DOFs of points with free ones are unknowns too (6 x 6 point blocks,
  // which the aggregation keeps whole), pinned: K row and column `pin_scale` on the diagonal,
  // zero right-hand side, so they stay zero.
  std::vector<std::uint8_t> pinned;  // per unknown (empty: none)
  double pin_scale = 1.0;
  std::vector<double> q0, r0;           // base state and its residual (size n_dofs)
  std::vector<double> f0;               // f_int(0) on free DOFs (thermal forces), else 0
  std::vector<double> full, fbuf;
  long products = 0;

  void apply(const double* x, double* y) {
    std::fill(full.begin(), full.end(), 0.0);
    for (std::size_t a = 0; a < free_dofs.size(); ++a)
      if (!is_pinned(a)) full[free_dofs[a]] = x[a];
    problem->residual(full.data(), fbuf.data(), 0.0);  // refreshes the halo from the owners
    for (std::size_t a = 0; a < free_dofs.size(); ++a)
      y[a] = is_pinned(a) ? pin_scale * x[a] : -(fbuf[free_dofs[a]] - f0[free_dofs[a]]);
    ++products;
  }
  bool is_pinned(std::size_t a) const { return !pinned.empty() && pinned[a]; }
};

PetscErrorCode kernel_mult(Mat A, Vec x, Vec y) {
  KernelOperator* op = nullptr;
  PetscCall(MatShellGetContext(A, &op));
  const PetscScalar* xa = nullptr;
  PetscScalar* ya = nullptr;
  PetscCall(VecGetArrayRead(x, &xa));
  PetscCall(VecGetArray(y, &ya));
  op->apply(xa, ya);
  PetscCall(VecRestoreArray(y, &ya));
  PetscCall(VecRestoreArrayRead(x, &xa));
  return 0;
}

struct Monitor {
  const ProgressFn* progress = nullptr;
  double interval_s = 2.0;
  double bnorm = 1.0;
  std::chrono::steady_clock::time_point last;
};

PetscErrorCode monitor(KSP, PetscInt it, PetscReal rnorm, void* ctx) {
  auto* m = static_cast<Monitor*>(ctx);
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - m->last).count() >= m->interval_s) {
    (*m->progress)(fmt::format("PETSc GMRES iteration {:>5}  residual {:.3e}", it,
                               rnorm / m->bnorm));
    m->last = now;
  }
  return 0;
}

// Owning handles, destroyed in reverse order (also when an exception leaves the solve).
struct Handles {
  Mat K = nullptr, P = nullptr;
  Vec x = nullptr, b = nullptr, w = nullptr;
  KSP ksp = nullptr;
  ~Handles() {
    KSPDestroy(&ksp);
    VecDestroy(&w);
    VecDestroy(&b);
    VecDestroy(&x);
    MatDestroy(&P);
    MatDestroy(&K);
  }
};

// Sets a PETSc option unless the user already gave it (PETSC_OPTIONS, solver.petsc_options).
void default_option(const char* name, const char* value) {
  PetscBool set = PETSC_FALSE;
  check(PetscOptionsHasName(nullptr, nullptr, name, &set), "PetscOptionsHasName");
  if (!set) check(PetscOptionsSetValue(nullptr, name, value), "PetscOptionsSetValue");
}

// The six rigid-body motions (translations; rotations about the points' centroid) on the free
// DOFs (zero on pinned ones), orthonormalised, as P's near null space: what the multigrid's
// coarse grids must represent.
void set_rigid_body_modes(Mat P, const PointCloud& cl, const KernelOperator& op, Index n_owned,
                          const Comm& comm) {
  const std::vector<std::int64_t>& free_dofs = op.free_dofs;
  double c[4] = {0, 0, 0, double(n_owned)};
  for (Index p = 0; p < n_owned; ++p)
    for (int d = 0; d < 3; ++d) c[d] += cl.x[p][d];
  comm.sum(c, 4);
  for (int d = 0; d < 3; ++d) c[d] /= std::max(c[3], 1.0);
  const Vec3 x0(c[0], c[1], c[2]);
  constexpr int kModes = 6;
  Vec modes[kModes];
  for (int m = 0; m < kModes; ++m) {
    check(MatCreateVecs(P, &modes[m], nullptr), "MatCreateVecs");
    PetscScalar* v = nullptr;
    check(VecGetArray(modes[m], &v), "VecGetArray");
    for (std::size_t a = 0; a < free_dofs.size(); ++a) {
      double q[kDofsPerPoint];
      rigid_motion(cl.x[free_dofs[a] / kDofsPerPoint], x0, m, 1.0, q);
      v[a] = op.is_pinned(a) ? 0.0 : q[free_dofs[a] % kDofsPerPoint];
    }
    check(VecRestoreArray(modes[m], &v), "VecRestoreArray");
    for (int l = 0; l < m; ++l) {  // Gram–Schmidt against the earlier modes
      PetscScalar dot = 0.0;
      check(VecDot(modes[m], modes[l], &dot), "VecDot");
      check(VecAXPY(modes[m], -dot, modes[l]), "VecAXPY");
    }
    PetscReal norm = 0.0;
    check(VecNormalize(modes[m], &norm), "VecNormalize");
  }
  MatNullSpace nsp = nullptr;
  check(MatNullSpaceCreate(PetscObjectComm(PetscObject(P)), PETSC_FALSE, kModes, modes, &nsp),
        "MatNullSpaceCreate");
  check(MatSetNearNullSpace(P, nsp), "MatSetNearNullSpace");
  check(MatNullSpaceDestroy(&nsp), "MatNullSpaceDestroy");
  for (int m = 0; m < kModes; ++m) check(VecDestroy(&modes[m]), "VecDestroy");
}

}  // namespace

PetscSession::PetscSession() {
  // Keep pdshell's own handling of signals (a crash reports where, not PETSc's hint).
  check(PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr), "PetscOptionsSetValue");
  check(PetscInitializeNoArguments(), "PetscInitialize");
}
PetscSession::~PetscSession() { PetscFinalize(); }

namespace {

SolveResult solve_once(const StaticProblem& problem, const SolverSettings& settings,
                       const ProgressFn& progress) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const ShellModel& model = *problem.model;
  const std::int64_t n = problem.n_dofs(), n_owned = problem.n_owned_dofs();
  const double tol = settings.tolerance_for(SolverKind::implicit);
  const long max_it = settings.max_iterations_for(SolverKind::implicit);
  const int restart = std::max(5, settings.gmres_restart);
  const Comm comm = problem.partition ? problem.partition->comm : Comm{};
  const bool verbose = progress && settings.progress_interval_s > 0.0;

  const bool multigrid = settings.multigrid(comm.size());
  KernelOperator op;
  op.problem = &problem;
  for (std::int64_t p = 0; p < n_owned / kDofsPerPoint; ++p) {
    bool any_free = false;
    for (int c = 0; c < kDofsPerPoint; ++c)
      any_free = any_free || !problem.fixed[kDofsPerPoint * p + c];
    for (int c = 0; c < kDofsPerPoint; ++c) {
      const std::int64_t i = kDofsPerPoint * p + c;
      if (!problem.fixed[i] || (multigrid && any_free)) op.free_dofs.push_back(i);
      if (multigrid && any_free) op.pinned.push_back(problem.fixed[i]);
    }
  }
  const auto n_local = static_cast<std::int64_t>(op.free_dofs.size());
  // Unknowns numbered process by process: this one's start is the sizes of those before it.
  const std::vector<std::int64_t> sizes = comm.all_gather({n_local});
  std::int64_t start = 0, n_global = 0;
  for (int r = 0; r < static_cast<int>(sizes.size()); ++r) {
    if (r < comm.rank()) start += sizes[r];
    n_global += sizes[r];
  }
  if (n_global > std::numeric_limits<PetscInt>::max())
    throw Error("solver", fmt::format("{} unknowns exceed this PETSc's 32-bit indices", n_global));

  SolveResult res;
  res.solver = "implicit";
  res.q = problem.initial_state();
  op.q0 = res.q;
  op.r0.assign(n, 0.0);
  op.fbuf.assign(n, 0.0);
  problem.residual(op.q0.data(), op.r0.data());
  op.full.assign(n, 0.0);
  op.f0.assign(n, 0.0);
  problem.residual(op.full.data(), op.f0.data(), 0.0);
  double bnorm = 0.0;
  for (std::int64_t i : op.free_dofs) bnorm += op.r0[i] * op.r0[i];  // 0 on pinned DOFs
  bnorm = std::sqrt(comm.sum(bnorm));
  if (n_global == 0 || bnorm == 0.0) {
    problem.expand(res.q.data());
    res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return res;
  }

  // Global unknown of every local DOF (−1: fixed), the halo's from its owners.
  std::vector<double> gid(n, -1.0);
  for (std::int64_t a = 0; a < n_local; ++a)
    if (!op.is_pinned(a)) gid[op.free_dofs[a]] = double(start + a);
  problem.exchange(gid.data());
  // Preconditioner rows: the owned unknowns (0..n_local), columns also the halo's unknowns.
  std::vector<std::int64_t> dof_map(n, -1), col_global;
  for (std::int64_t a = 0; a < n_local; ++a)
    if (!op.is_pinned(a)) dof_map[op.free_dofs[a]] = a;
  for (std::int64_t i = n_owned; i < n; ++i)
    if (gid[i] >= 0.0) {
      dof_map[i] = n_local + static_cast<std::int64_t>(col_global.size());
      col_global.push_back(static_cast<std::int64_t>(gid[i]));
    }
  SparseMatrix Kb = assemble_bond_stiffness(
      model, dof_map, n_local + static_cast<std::int64_t>(col_global.size()),
      /*symmetric_drilling=*/true, settings.preconditioner_radius, &problem.ghosts());
  auto global_col = [&](std::int64_t c) {
    return static_cast<PetscInt>(c < n_local ? start + c : col_global[c - n_local]);
  };

  if (!op.pinned.empty()) {  // the pinned rows' diagonal: the mean of the others'
    double d[2] = {0.0, 0.0};
    for (std::int64_t a = 0; a < n_local; ++a)
      if (!op.pinned[a]) d[0] += Kb.coeff(a, a), d[1] += 1.0;
    comm.sum(d, 2);
    if (d[0] > 0.0) op.pin_scale = d[0] / d[1];
  }

  Handles h;
  const auto nl = static_cast<PetscInt>(n_local), ng = static_cast<PetscInt>(n_global);
  {
    std::vector<PetscInt> d_nnz(nl, 0), o_nnz(nl, 0);
    for (PetscInt a = 0; a < nl; ++a) {
      for (SparseMatrix::InnerIterator it(Kb, a); it; ++it) ++(it.col() < n_local ? d_nnz : o_nnz)[a];
      if (op.is_pinned(a)) d_nnz[a] = 1;
    }
    check(MatCreate(PETSC_COMM_WORLD, &h.P), "MatCreate");
    check(MatSetSizes(h.P, nl, nl, ng, ng), "MatSetSizes");
    if (multigrid) check(MatSetBlockSize(h.P, kDofsPerPoint), "MatSetBlockSize");
    check(MatSetType(h.P, MATAIJ), "MatSetType");
    check(MatSeqAIJSetPreallocation(h.P, 0, d_nnz.data()), "MatSeqAIJSetPreallocation");
    check(MatMPIAIJSetPreallocation(h.P, 0, d_nnz.data(), 0, o_nnz.data()),
          "MatMPIAIJSetPreallocation");
    std::vector<PetscInt> cols;
    std::vector<PetscScalar> vals;
    for (PetscInt a = 0; a < nl; ++a) {
      cols.clear();
      vals.clear();
      for (SparseMatrix::InnerIterator it(Kb, a); it; ++it) {
        cols.push_back(global_col(it.col()));
        vals.push_back(it.value());
      }
      if (op.is_pinned(a)) cols.push_back(global_col(a)), vals.push_back(op.pin_scale);
      const PetscInt row = static_cast<PetscInt>(start) + a;
      check(MatSetValues(h.P, 1, &row, static_cast<PetscInt>(cols.size()), cols.data(),
                         vals.data(), INSERT_VALUES),
            "MatSetValues");
    }
    check(MatAssemblyBegin(h.P, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    check(MatAssemblyEnd(h.P, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
    Kb = SparseMatrix();  // PETSc holds it now
    // A row's sparsification scale of a halo neighbour is that of its partial local family, so
    // the rows of two processes differ slightly where they meet: (P + Pᵀ)/2 is symmetric, as
    // the overlapping subdomains' Cholesky factorisations need.
    // One process's matrix is symmetric already.
    if (comm.distributed()) {
      Mat Pt = nullptr;
      check(MatTranspose(h.P, MAT_INITIAL_MATRIX, &Pt), "MatTranspose");
      check(MatAXPY(h.P, 1.0, Pt, DIFFERENT_NONZERO_PATTERN), "MatAXPY");
      check(MatDestroy(&Pt), "MatDestroy");
      check(MatScale(h.P, 0.5), "MatScale");
    }
    check(MatSetOption(h.P, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
    if (multigrid) {
      check(MatSetBlockSize(h.P, kDofsPerPoint), "MatSetBlockSize");
      set_rigid_body_modes(h.P, model.cloud(), op, problem.n_owned_points(), comm);
    }
  }
  check(MatCreateShell(PETSC_COMM_WORLD, nl, nl, ng, ng, &op, &h.K), "MatCreateShell");
  check(MatShellSetOperation(h.K, MATOP_MULT, reinterpret_cast<void (*)(void)>(kernel_mult)),
        "MatShellSetOperation");
  check(MatCreateVecs(h.P, &h.x, &h.b), "MatCreateVecs");
  check(VecDuplicate(h.b, &h.w), "VecDuplicate");
  {
    PetscScalar* ba = nullptr;
    check(VecGetArray(h.b, &ba), "VecGetArray");
    for (std::int64_t a = 0; a < n_local; ++a) ba[a] = op.r0[op.free_dofs[a]];
    check(VecRestoreArray(h.b, &ba), "VecRestoreArray");
  }

  // The documented default (implicit_petsc.hpp); the user's options win.
  if (!settings.petsc_options.empty())
    check(PetscOptionsInsertString(nullptr, settings.petsc_options.c_str()),
          "PetscOptionsInsertString (solver.petsc_options)");
  default_option("-sub_pc_type", "cholesky");
  default_option("-sub_pc_factor_mat_solver_type", "cholmod");
  check(KSPCreate(PETSC_COMM_WORLD, &h.ksp), "KSPCreate");
  check(KSPSetOperators(h.ksp, h.K, h.P), "KSPSetOperators");
  check(KSPSetType(h.ksp, KSPGMRES), "KSPSetType");
  check(KSPGMRESSetRestart(h.ksp, restart), "KSPGMRESSetRestart");
  check(KSPGMRESSetCGSRefinementType(h.ksp, KSP_GMRES_CGS_REFINE_IFNEEDED),
        "KSPGMRESSetCGSRefinementType");
  check(KSPSetPCSide(h.ksp, PC_RIGHT), "KSPSetPCSide");
  // Stop at half the tolerance on GMRES's residual estimate, so the true one is within it.
  check(KSPSetTolerances(h.ksp, 0.5 * tol, PETSC_DEFAULT, PETSC_DEFAULT,
                         static_cast<PetscInt>(max_it)),
        "KSPSetTolerances");
  PC pc = nullptr;
  check(KSPGetPC(h.ksp, &pc), "KSPGetPC");
  if (multigrid) {
    // Tuned on the examples (docs/cluster.md): a coarser aggregation graph (drop couplings
    // below 0.05 of the diagonal's) and three Chebyshev smoothing steps per level.
    default_option("-pc_gamg_threshold", "0.05");
    default_option("-mg_levels_ksp_max_it", "3");
    check(PCSetType(pc, PCGAMG), "PCSetType");
  } else {
    check(PCSetType(pc, PCASM), "PCSetType");
    // Overlap 3 ≈ the horizon (3 spacings): docs/cluster.md.
    check(PCASMSetOverlap(pc, 3), "PCASMSetOverlap");
  }
  Monitor mon{&progress, settings.progress_interval_s, bnorm, Clock::now()};
  if (verbose) check(KSPMonitorSet(h.ksp, monitor, &mon, nullptr), "KSPMonitorSet");
  check(KSPSetFromOptions(h.ksp), "KSPSetFromOptions");
  check(KSPSetUp(h.ksp), "KSPSetUp");
  try {
    if (!multigrid) check(PCSetUpOnBlocks(pc), "PCSetUpOnBlocks (factorising the preconditioner)");
  } catch (const Error& e) {
    throw Error("solver.preconditioner", e.reason());
  }
  res.setup_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (verbose) {
    KSPType kt = nullptr;
    PCType pt = nullptr;
    KSPGetType(h.ksp, &kt);
    PCGetType(pc, &pt);
    progress(fmt::format("implicit (PETSc {} / {}): {} unknowns on {} process{}, preconditioner "
                         "ready in {:.2f} s",
                         kt, pt, n_global, comm.size(), comm.size() == 1 ? "" : "es", res.setup_s));
  }

  check(KSPSolve(h.ksp, h.b, h.x), "KSPSolve");
  KSPConvergedReason reason;
  PetscInt its = 0;
  check(KSPGetConvergedReason(h.ksp, &reason), "KSPGetConvergedReason");
  check(KSPGetIterationNumber(h.ksp, &its), "KSPGetIterationNumber");
  // The true residual b − K x, measured as the serial solver does.
  check(MatMult(h.K, h.x, h.w), "MatMult");
  check(VecAYPX(h.w, -1.0, h.b), "VecAYPX");
  PetscReal rnorm = 0.0;
  check(VecNorm(h.w, NORM_2, &rnorm), "VecNorm");
  const double rel = rnorm / bnorm;
  {
    const PetscScalar* xa = nullptr;
    check(VecGetArrayRead(h.x, &xa), "VecGetArrayRead");
    for (std::int64_t a = 0; a < n_local; ++a)
      if (!op.is_pinned(a)) res.q[op.free_dofs[a]] += xa[a];
    check(VecRestoreArrayRead(h.x, &xa), "VecRestoreArrayRead");
  }
  problem.expand(res.q.data());
  problem.exchange(res.q.data());
  res.iterations = its;
  res.residual = rel;
  res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!std::isfinite(rel))
    throw Error::collective(
        "solver", "implicit solve produced NaN/Inf (check the input for degenerate data)");
  if (rel > tol)
    throw Error("solver.max_iterations",
                fmt::format("implicit solve (PETSc) did not converge: relative residual {:.3e} "
                            "after {} iterations (tolerance {:.1e}; PETSc reason {})",
                            rel, its, tol, KSPConvergedReasons[reason]));
  return res;
}

}  // namespace

SolveResult solve_implicit_petsc(const StaticProblem& problem, const SolverSettings& settings,
                                 const ProgressFn& progress) {
  // As the serial solver: a sparsified preconditioner that stalls, or is not positive definite
  // (broken bonds; PETSc then ends the Krylov solve as failed), is replaced by the whole-family
  // one. The convergence test is on global norms, so every process retries alike; an error of
  // one process alone (solver.preconditioner) ends the run.
  try {
    return solve_once(problem, settings, progress);
  } catch (const Error& e) {
    if (settings.preconditioner_radius <= 0.0 || e.where() != "solver.max_iterations") throw;
    if (progress)
      progress(fmt::format("implicit (PETSc): {}; retrying with the whole-family preconditioner",
                           e.reason()));
  }
  SolverSettings s = settings;
  s.preconditioner_radius = 0.0;
  return solve_once(problem, s, progress);
}

}  // namespace pdshell
