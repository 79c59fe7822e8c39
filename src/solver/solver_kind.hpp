// The solver kinds, in one table: what `solver.type` may name, what each kind needs and
// accepts, and which of its settings it reads. Every decision that depends on the kind (the
// reader's cross-checks, check_supported, the memory estimate, whether it runs distributed) reads
// this table; the run functions are in run/run.cpp (`kRunners`, one per kind, in this order).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/limits.hpp"

namespace pdshell {

class YamlMap;
struct SolverSettings;
struct QuasiStaticSettings;
struct ExplicitSettings;

enum class SolverKind : int { implicit = 0, adr, quasi_static, explicit_dynamics };
constexpr int kSolverKinds = 4;

// The settings a case's `solver` section fills: the common ones and each kind's own.
struct SolverSection {
  SolverSettings& common;
  QuasiStaticSettings& quasi_static;
  ExplicitSettings& explicit_dynamics;
};

struct SolverKindInfo {
  SolverKind kind;
  const char* name;        // solver.type
  bool is_static;          // solves for equilibrium: needs supports that hold every rigid motion
  bool distributed;        // runs on several processes (implicit: in a build with PETSc)
  SolverMemory memory;     // what it allocates besides the model (core/limits.hpp)
  bool dynamic;            // time-dependent inputs: contact, temperature histories, velocities
  bool load_channels;      // loads and constraints with their own history
  // Reads the kind's own keys of the solver section (nullptr: it has none).
  void (*read)(YamlMap& solver, SolverSection& into);
};

// A case's solver section: `type`, that kind's own keys (its `read`), then the common keys
// (SolverSettings::read). Not finished: the caller checks for unknown keys.
void read_solver_section(YamlMap& solver, SolverSection into);

// The table, in SolverKind order.
const std::vector<SolverKindInfo>& solver_kinds();
const SolverKindInfo& solver_kind(SolverKind kind);
inline const char* solver_name(SolverKind kind) { return solver_kind(kind).name; }
std::optional<SolverKind> find_solver_kind(const std::string& name);
std::string solver_kind_names();  // "implicit, adr, quasi_static, explicit"

}  // namespace pdshell
