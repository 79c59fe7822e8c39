// The solver sections' readers: each settings struct reads its own keys, with its members'
// initialisers as the defaults, and validates them (messages name the file and key).
#include "core/yaml_map.hpp"
#include "solver/explicit.hpp"
#include "solver/static_problem.hpp"
#include "solver/quasi_static.hpp"

namespace pdshell {

double SolverSettings::tolerance_for(SolverKind solver) const {
  if (tolerance > 0.0) return tolerance;
  if (solver == SolverKind::adr) return kAdrDefaultTolerance;
  return equilibrium_step ? kStepDefaultTolerance : kImplicitDefaultTolerance;
}

long SolverSettings::max_iterations_for(SolverKind solver) const {
  if (max_iterations > 0) return max_iterations;
  return solver == SolverKind::adr ? 1000000 : 2000;
}

void SolverSettings::read(YamlMap& solver) {
  tolerance = solver.get_double("tolerance", tolerance);
  if (solver.has("tolerance") && !(tolerance > 0.0 && tolerance < 1.0))
    solver.fail("tolerance", "must be in (0, 1)");
  max_iterations = solver.get_int("max_iterations", max_iterations);
  if (max_iterations < 0) solver.fail("max_iterations", "must not be negative");
  gmres_restart = static_cast<int>(solver.get_int("gmres_restart", gmres_restart));
  if (gmres_restart < 5) solver.fail("gmres_restart", "must be at least 5");
  progress_interval_s = solver.get_double("progress_interval", progress_interval_s);
  preconditioner_radius = solver.get_double("preconditioner_radius", preconditioner_radius);
  if (preconditioner_radius != 0.0 && preconditioner_radius < 1.0)
    solver.fail("preconditioner_radius", "must be 0 (whole family) or >= 1 (in spacings)");
  if (solver.has("preconditioner")) {
    const std::string pc = solver.get_string("preconditioner", "auto");
    if (pc == "auto")
      preconditioner = Preconditioner::automatic;
    else if (pc == "factor")
      preconditioner = Preconditioner::factor;
    else if (pc == "multigrid")
      preconditioner = Preconditioner::multigrid;
    else
      solver.fail("preconditioner",
                  "unknown preconditioner '" + pc + "' (known: auto, factor, multigrid)");
    if (preconditioner == Preconditioner::multigrid && type != SolverKind::implicit)
      solver.fail("preconditioner", std::string("multigrid is for solver.type implicit, not ") +
                                        solver_name(type));
  }
  petsc_options = solver.get_string("petsc_options", petsc_options);
}

void read_solver_section(YamlMap& solver, SolverSection s) {
  const std::string name = solver.get_string("type", solver_name(s.common.type));
  const auto kind = find_solver_kind(name);
  if (!kind) solver.fail("type", "unknown solver '" + name + "' (known: " + solver_kind_names() + ")");
  s.common.type = *kind;
  if (const auto read = solver_kind(*kind).read) read(solver, s);
  s.common.read(solver);
}

void read_history(YamlMap& solver, std::vector<std::pair<double, double>>& h_out) {
  YAML::Node h = solver.raw("history");
  if (!h || h.IsNull()) return;
  if (!h.IsSequence() || h.size() < 2)
    solver.fail("history", "expected a list of at least two [time, factor] pairs");
  h_out.clear();
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!h[i].IsSequence() || h[i].size() != 2)
      solver.fail("history", "expected [time, factor] pairs");
    const double t = YamlMap::to_double(h[i][0], solver.where("history"));
    const double f = YamlMap::to_double(h[i][1], solver.where("history"));
    if (!h_out.empty() && !(t > h_out.back().first)) solver.fail("history", "times must increase");
    h_out.push_back({t, f});
  }
}

const char* QuasiStaticSettings::inner_name() const {
  static const char* names[] = {"implicit", "adr", "adr_steps"};
  return names[static_cast<int>(inner)];
}

void QuasiStaticSettings::read(YamlMap& solver) {
  steps = static_cast<int>(solver.get_int("steps", steps));
  if (steps < 1) solver.fail("steps", "must be at least 1");
  const std::string in = solver.get_string("inner", inner_name());
  bool known = false;
  for (Inner k : {Inner::implicit, Inner::adr, Inner::adr_steps}) {
    inner = k;
    if (in == inner_name()) {
      known = true;
      break;
    }
  }
  if (!known)
    solver.fail("inner", "unknown equilibrium solver '" + in + "' (known: implicit, adr, adr_steps)");
  iterations_per_step = static_cast<int>(solver.get_int("iterations_per_step", iterations_per_step));
  if (iterations_per_step < 1) solver.fail("iterations_per_step", "must be at least 1");
  max_rounds = static_cast<int>(solver.get_int("max_rounds", max_rounds));
  if (max_rounds < 1) solver.fail("max_rounds", "must be at least 1");
  read_history(solver, history);
}

void ExplicitSettings::read(YamlMap& solver) {
  end_time = solver.require_double("end_time");
  if (!(end_time > 0.0)) solver.fail("end_time", "must be positive (s)");
  dt = solver.get_double("dt", dt);
  if (solver.has("dt") && !(dt > 0.0)) solver.fail("dt", "must be positive (s)");
  safety = solver.get_double("safety", safety);
  if (!(safety > 0.0 && safety <= 1.0)) solver.fail("safety", "must be in (0, 1]");
  allow_unstable_dt = solver.get_bool("allow_unstable_dt", allow_unstable_dt);
  damping = solver.get_double("damping", damping);
  if (!(damping >= 0.0)) solver.fail("damping", "must not be negative (1/s)");
  if (YAML::Node o = solver.raw("output_every"); o && !o.IsNull()) {
    if (o.IsScalar()) {
      output_every = solver.require_int("output_every");
      if (output_every < 1) solver.fail("output_every", "must be at least 1 (steps)");
    } else {
      YamlMap om(o, solver.file(), solver.path() + (solver.path().empty() ? "" : ".") + "output_every");
      if (om.has("steps") == om.has("time")) om.fail("", "give exactly one of steps or time (s)");
      output_every = om.get_int("steps", 0);
      output_interval = om.get_double("time", 0.0);
      if (om.has("steps") && output_every < 1) om.fail("steps", "must be at least 1");
      if (om.has("time") && !(output_interval > 0.0)) om.fail("time", "must be positive (s)");
      om.finish();
    }
  }
  energy_every = solver.get_int("energy_every", energy_every);
  if (energy_every < 0) solver.fail("energy_every", "must not be negative (steps)");
  checkpoint_every = solver.get_int("checkpoint_every", checkpoint_every);
  if (checkpoint_every < 0) solver.fail("checkpoint_every", "must not be negative (steps)");
  read_history(solver, history);
  progress_interval_s = solver.get_double("progress_interval", progress_interval_s);
}

void ContactPlane::read(YamlMap& m) {
  const std::string type = m.get_string("type", "plane");
  if (type != "plane") m.fail("type", "unknown contact type '" + type + "' (known: plane)");
  point = m.require_vec3("point");
  const Vec3 nrm = m.require_vec3("normal");
  if (!(nrm.norm() > 0.0)) m.fail("normal", "must not be zero");
  normal = nrm.normalized();
  stiffness = m.get_double("stiffness", stiffness);
  if (m.has("stiffness") && !(stiffness > 0.0))
    m.fail("stiffness", "must be positive (N/m per point; leave it out for the automatic one)");
  stiffness_factor = m.get_double("stiffness_factor", stiffness_factor);
  if (m.has("stiffness_factor") && m.has("stiffness"))
    m.fail("stiffness_factor", "give stiffness or stiffness_factor, not both");
  if (!(stiffness_factor > 0.0 && stiffness_factor <= 1.0))
    m.fail("stiffness_factor", "must be in (0, 1]");
  m.finish();
}

}  // namespace pdshell
