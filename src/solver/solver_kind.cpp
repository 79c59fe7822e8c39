#include "solver/solver_kind.hpp"

#include "core/yaml_map.hpp"
#include "solver/explicit.hpp"
#include "solver/static_problem.hpp"
#include "solver/quasi_static.hpp"

namespace pdshell {
namespace {

void read_quasi_static(YamlMap& solver, SolverSection& s) { s.quasi_static.read(solver); }
void read_explicit(YamlMap& solver, SolverSection& s) { s.explicit_dynamics.read(solver); }

}  // namespace

const std::vector<SolverKindInfo>& solver_kinds() {
  //  kind, name, static, distributed, memory, dynamic, load channels, own keys
  static const std::vector<SolverKindInfo> table = {
      {SolverKind::implicit, "implicit", true, true, SolverMemory::factorised, false, false,
       nullptr},
      {SolverKind::adr, "adr", true, true, SolverMemory::vectors, false, false, nullptr},
      {SolverKind::quasi_static, "quasi_static", true, false, SolverMemory::factorised, false,
       true, read_quasi_static},
      {SolverKind::explicit_dynamics, "explicit", false, true, SolverMemory::vectors, true, false,
       read_explicit},
  };
  return table;
}

const SolverKindInfo& solver_kind(SolverKind kind) {
  return solver_kinds()[static_cast<std::size_t>(kind)];
}

std::optional<SolverKind> find_solver_kind(const std::string& name) {
  for (const auto& k : solver_kinds())
    if (name == k.name) return k.kind;
  return std::nullopt;
}

std::string solver_kind_names() {
  std::vector<std::string> names;
  for (const auto& k : solver_kinds()) names.push_back(k.name);
  return join_names(names);
}

}  // namespace pdshell
