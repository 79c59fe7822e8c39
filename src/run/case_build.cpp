#include "run/case_build.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "points/joints.hpp"

namespace pdshell {

Case build_case(CaseSpec s) {
  Case c;
  c.file = s.file;
  c.name = s.name;
  c.model = s.model.options;
  c.cloud.materials = std::move(s.materials);
  // The parts, in order, then joined where they meet.
  std::vector<std::pair<Index, std::vector<int>>> layer_dofs;  // fictitious point -> fixed DOFs
  std::vector<std::pair<std::string, std::string>> support_sets;  // (support name, its set)
  std::vector<MeshIds> meshes;
  PartOutputs built{layer_dofs, support_sets, meshes, c.warnings};
  // The even clamp image (Ghost::coupling) belongs to the shear correction: with the bond shear
  // of the other formulations it would only move where the clamp's shear sits.
  if (s.model.options.shear_correction)
    for (PartPlan& plan : s.parts)
      for (EdgeSupport& es : plan.surface.supports) es.even_clamp_image = es.mirror;
  for (PartPlan& plan : s.parts) add_part(c.cloud, plan, built);
  s.parts.clear();
  if (c.cloud.parts.size() > 1) {
    double smin = c.cloud.parts[0].spacing;
    for (const auto& p : c.cloud.parts) smin = std::min(smin, p.spacing);
    std::vector<Index> joined;
    join_parts(c.cloud, s.model.join_tolerance * smin, &layer_dofs, &c.cloud.ghosts, &joined);
    for (auto& mesh : meshes)
      for (auto& [tag, p] : mesh.points) p = joined[p];
  }
  c.cloud.finalize();
  {  // The families' size before they are built: π m² bonds per point, at most the part's points.
    std::vector<double> n_part(c.cloud.parts.size(), 0.0);
    for (Index o = 0; o < c.cloud.n_owners(); ++o) n_part[c.cloud.owner_part[o]] += 1.0;
    std::int64_t nb = 0;
    for (std::size_t k = 0; k < n_part.size(); ++k)
      nb += estimate_bonds(n_part[k], c.cloud.parts[k].horizon_factor);
    check_memory(s.where_file + ": model", estimate_memory(c.cloud.n_points(), nb),
                 SolverMemory::none, "");
  }
  auto& real = c.cloud.sets["all"];
  for (Index p = 0; p < c.cloud.n_points(); ++p)
    if (!c.cloud.fictitious[p]) real.push_back(p);

  const std::int64_t nd = std::int64_t{kDofsPerPoint} * c.cloud.n_points();
  c.f_ext.assign(nd, 0.0);
  c.fixed.assign(nd, 0);
  c.prescribed.assign(nd, 0.0);
  for (const auto& [p, dofs] : layer_dofs)
    for (int a : dofs) c.fixed[kDofsPerPoint * p + a] = 1;
  for (const auto& g : c.cloud.ghosts)  // dependent DOFs: not unknowns of the solvers
    for (int a = 0; a < kDofsPerPoint; ++a) c.fixed[kDofsPerPoint * g.point + a] = 1;
  c.support_of.assign(nd, -1);
  for (const auto& [name, set] : support_sets) {
    const auto it = c.cloud.sets.find(set);
    if (it == c.cloud.sets.end()) continue;
    const int group = static_cast<int>(c.support_names.size());
    c.support_names.push_back(name);
    for (Index p : it->second)  // the DOFs its layers (or images) hold; constraints claim theirs
      for (int a = 0; a < kDofsPerPoint; ++a) {
        const std::int64_t d = std::int64_t{kDofsPerPoint} * p + a;
        if (c.fixed[d] && c.support_of[d] < 0) c.support_of[d] = group;
      }
  }

  // The entries that act on the points, in the order of loads/loads.hpp.
  const Selector sel(c.cloud, meshes);
  for (RegionSpec& rs : s.regions) apply_region(sel, c.cloud, rs);
  const std::vector<TemperatureLoad> temperatures =
      resolve_temperatures(sel, c.cloud, s.temperatures);
  apply_temperatures(temperatures, 0.0, c.cloud.temperature);
  LoadTargets targets{c.cloud,    c.f_ext,          c.fixed,        c.prescribed,
                      c.channels, c.membrane_edge_loads, c.support_names, c.support_of};
  for (const LoadSpec& l : s.loads) apply_load(sel, targets, l);
  for (const ConstraintSpec& cs : s.constraints) apply_constraint(sel, targets, cs);
  if (s.has_initial_velocity) {
    c.initial_velocity.assign(nd, 0.0);
    apply_initial_velocity(sel, s.velocities, c.initial_velocity);
  }

  c.solver = s.solver;
  c.quasi_static = s.quasi_static;
  c.explicit_dynamics = std::move(s.explicit_dynamics);
  if (s.timed_temperature) c.explicit_dynamics.temperature = temperatures;
  c.output = std::move(s.output);
  for (const ProbeSpec& ps : s.probes) {
    OutputSettings::Probe probe;
    probe.name = ps.name;
    for (Index p : sel.select(ps.selection))
      if (!c.cloud.fictitious[p]) probe.points.push_back(p);
    if (probe.points.empty()) ps.where.fail("", "the probe selects no material points");
    c.output.probes.push_back(std::move(probe));
  }
  return c;
}

Case read_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return build_case(read_case_spec(file, overrides));
}

Case read_case_text(const std::string& text, const std::string& file,
                    const std::vector<std::string>& overrides) {
  return build_case(read_case_spec_text(text, file, overrides));
}

}  // namespace pdshell
