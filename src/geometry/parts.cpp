#include "geometry/parts.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"
#include "core/random.hpp"

namespace pdshell {

double Thickness::draw() {
  if (!random) return mean;
  if (!normal) return mean + spread * (2.0 * uniform01(gen) - 1.0);
  for (;;) {
    const double z = standard_normal(gen);
    if (std::abs(z) <= 3.0) return mean + spread * z;
  }
}

namespace {

// A clamped group narrower than the horizon leaves the families of the material points next
// to it reaching past the clamp (a softer support than intended): a warning. The group's width
// is how far its fictitious points of part k lie from the part's nearest material point (N
// rows of elements of side h: N h, with points per element or per node).
void warn_narrow_clamp(const PointCloud& cloud, const std::string& where,
                     const std::string& group, Index k, std::vector<std::string>& warnings) {
  const Part& part = cloud.parts[k];
  const auto fict = cloud.sets.find(part.name + "." + group);
  const auto real = cloud.sets.find(part.name);
  if (fict == cloud.sets.end() || real == cloud.sets.end() || real->second.empty()) return;
  const double delta = part.delta();
  // Hash grid of the material points, cell δ: a point within δ is in the 27 cells around.
  auto cell = [delta](const Vec3& x, int d) {
    return static_cast<std::int64_t>(std::floor(x[d] / delta));
  };
  auto key = [](std::int64_t i, std::int64_t j, std::int64_t l) {
    return (i * 73856093) ^ (j * 19349663) ^ (l * 83492791);
  };
  std::unordered_multimap<std::int64_t, Index> grid;
  for (Index p : real->second)
    grid.insert({key(cell(cloud.x[p], 0), cell(cloud.x[p], 1), cell(cloud.x[p], 2)), p});
  double width = 0.0;
  for (Index f : fict->second) {
    if (!cloud.fictitious[f]) continue;
    const Vec3& x = cloud.x[f];
    double d2 = std::numeric_limits<double>::infinity();
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dl = -1; dl <= 1; ++dl) {
          const auto range =
              grid.equal_range(key(cell(x, 0) + di, cell(x, 1) + dj, cell(x, 2) + dl));
          for (auto it = range.first; it != range.second; ++it)
            d2 = std::min(d2, (cloud.x[it->second] - x).squaredNorm());
        }
    if (!(d2 < delta * delta)) return;  // a point at least δ from the material: wide enough
    width = std::max(width, std::sqrt(d2));
  }
  if (width == 0.0 || width >= delta * (1.0 - 1e-9)) return;
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::string(buf);
  };
  warnings.push_back(
      where + ": the clamped group \"" + group + "\" of part \"" +
      part.name + "\" is " + num(width) + " m wide (its points lie at most that far from the " +
      "part's material points), narrower than the horizon delta = " + num(delta) +
      " m: the families next to it reach past the clamp, a softer support (clamp at least " +
      std::to_string(static_cast<int>(std::ceil(part.horizon_factor - 1e-9))) +
      " rows of elements, ceil(m))");
}


}  // namespace

void add_part(PointCloud& cloud, PartPlan& plan, PartOutputs& out) {
  if (!plan.mesh) {
    SurfaceSpec& sp = plan.surface;
    for (const auto& es : sp.supports)
      out.support_sets.push_back({sp.name + "." + es.edge, sp.name + "." + es.edge + ".layers"});
    try {
      add_surface(cloud, sp, &out.layer_dofs, &cloud.ghosts);
    } catch (const Error& e) {
      throw Error(plan.where, e.reason());
    }
    if (plan.thickness.random) {  // the owners of the new part, in point order
      const Index id = static_cast<Index>(cloud.parts.size()) - 1;
      for (Index o = 0; o < cloud.n_owners(); ++o)
        if (cloud.owner_part[o] == id) cloud.owner_thickness[o] = plan.thickness.draw();
    }
    return;
  }
  const Index first_point = cloud.n_points();
  std::vector<Index> added;
  if (!plan.per_node) {
    const std::string& name = plan.elements.name;
    for (const auto& G : plan.clamped) out.support_sets.push_back({name + "." + G, name + "." + G});
    try {
      added.push_back(add_gmsh_part(cloud, plan.data, plan.elements));
    } catch (const Error& e) {
      throw Error(plan.file_where + " (" + e.where() + ")", e.reason());
    }
  } else {
    try {
      added = add_gmsh_nodes(cloud, plan.data, plan.nodes);
    } catch (const Error& e) {
      throw Error(plan.file_where + " (" + e.where() + ")", e.reason());
    }
  }
  MeshIds ids{plan.file_given, plan.per_node, added, {}};
  if (plan.want_ids) {
    const double scale = plan.per_node ? plan.nodes.scale : plan.elements.scale;
    const std::string file = (plan.per_node ? plan.nodes.file : plan.elements.file).string();
    try {
      ids.points = gmsh_tag_points(plan.data, ids.per_node, plan.id_groups, cloud, first_point,
                                   cloud.n_points(), scale, file);
    } catch (const Error& e) {
      throw Error(plan.file_where + " (" + e.where() + ")", e.reason());
    }
  }
  out.meshes.push_back(std::move(ids));
  std::vector<char> fixed(cloud.n_points(), 0);
  for (Index k : added)
    for (Index p : cloud.sets[cloud.parts[k].name + ".fictitious"])
      if (!fixed[p]) {
        fixed[p] = 1;
        out.layer_dofs.push_back({p, {0, 1, 2, 3, 4, 5}});
      }
  for (std::size_t i = 0; i < added.size(); ++i)
    if (plan.spacing_of[i] > 0.0) cloud.parts[added[i]].spacing = plan.spacing_of[i];
  if (plan.per_node && !plan.clamped.empty())
    for (Index k : added)
      out.support_sets.push_back({cloud.parts[k].name + ".clamped", cloud.parts[k].name + ".fictitious"});
  for (const std::string& group : plan.clamped)
    for (Index k : added) warn_narrow_clamp(cloud, plan.clamped_where, group, k, out.warnings);
}

}  // namespace pdshell
