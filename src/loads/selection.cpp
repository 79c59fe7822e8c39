#include "loads/selection.hpp"

#include <muParser.h>

#include <algorithm>
#include <limits>

#include "core/error.hpp"

namespace pdshell {

const std::vector<Index>& Selector::find_set(const Where& w, const std::string& key,
                                             const std::string& name, bool edges_only) const {
  std::string full = name;
  if (!cloud_.sets.count(full) && cloud_.parts.size() == 1) full = cloud_.parts[0].name + "." + name;
  const bool ok = cloud_.sets.count(full) && (!edges_only || cloud_.edge_lengths.count(full));
  if (!ok) {
    std::vector<std::string> names;
    for (auto& [k, v] : cloud_.sets)
      if (!edges_only || cloud_.edge_lengths.count(k)) names.push_back(k);
    w.fail(key, std::string("no ") + (edges_only ? "edge" : "set") + " named '" + name +
                    "' (known: " + join_names(names) + ")");
  }
  return cloud_.sets.at(full);
}

std::string Selector::resolved_set_name(const std::string& name) const {
  if (!cloud_.sets.count(name) && cloud_.parts.size() == 1) return cloud_.parts[0].name + "." + name;
  return name;
}

Index Selector::part_index(const std::string& name) const {
  for (std::size_t i = 0; i < cloud_.parts.size(); ++i)
    if (cloud_.parts[i].name == name) return static_cast<Index>(i);
  return -1;
}

Index Selector::part_key(const Selection& s) const {
  if (!s.has_part) return -1;
  const Index k = part_index(s.part);
  if (k < 0) s.where.fail("part", "no part named '" + s.part + "'");
  return k;
}

Index Selector::part_of_selection(const Selection& s) const {
  if (s.has_part) return part_key(s);
  if (s.by != Selection::By::set || !s.set_given) return -1;
  const std::string set = resolved_set_name(s.set);
  if (const Index k = part_index(set); k >= 0) return k;
  const auto dot = set.find('.');
  return dot == std::string::npos ? Index{-1} : part_index(set.substr(0, dot));
}

std::vector<double> Selector::expression_at(const Where& w, const std::string& key,
                                            const std::string& expr,
                                            const std::vector<Index>& pts) const {
  std::vector<double> out(pts.size());
  try {
    mu::Parser parser;
    double x = 0, y = 0, z = 0;
    parser.DefineVar("x", &x);
    parser.DefineVar("y", &y);
    parser.DefineVar("z", &z);
    parser.DefineConst("pi", 3.14159265358979323846);
    parser.SetExpr(expr);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Vec3& p = cloud_.x[pts[i]];
      x = p[0], y = p[1], z = p[2];
      out[i] = parser.Eval();
    }
  } catch (const mu::Parser::exception_type& e) {
    w.fail(key, "cannot evaluate '" + expr + "': " + e.GetMsg());
  }
  return out;
}

// Points selected by the ids of a mesh part's nodes (`points: nodes`) or elements (`points:
// elements`); `part` names the part when there are several meshes (and, for a mesh of several
// parts, restricts the nodes to that part's).
std::vector<Index> Selector::select_ids(const Selection& s) const {
  const bool nodes = s.by == Selection::By::nodes;
  const std::string key = nodes ? "nodes" : "elements";
  const char* what = nodes ? "node" : "element";
  const Index part = part_key(s);
  const MeshIds* mesh = nullptr;
  for (const MeshIds& r : meshes_)
    if (part < 0 ? meshes_.size() == 1
                 : std::find(r.parts.begin(), r.parts.end(), part) != r.parts.end())
      mesh = &r;
  if (!mesh)
    s.where.fail(part < 0 ? key : "part",
                 meshes_.empty() ? std::string("selects mesh ") + what +
                                       " ids, but no part is a mesh (geometry: {type: mesh})"
                 : part < 0      ? "the structure has several meshes: name the part (part: ...)"
                                 : "part '" + cloud_.parts[part].name + "' is not made of a mesh");
  if (mesh->per_node != nodes)
    s.where.fail(key, "the mesh " + mesh->file + " has one point per " +
                          (nodes ? "element (points: elements): select by elements"
                                 : "node (points: nodes): select by nodes"));
  std::vector<Index> out;
  for (const long long id : s.ids) {
    const auto it = mesh->points.find(id);
    if (it == mesh->points.end())
      s.where.fail(key, std::string("no ") + what + " " + std::to_string(id) + " in the mesh " +
                            mesh->file + (nodes ? " (or a node of no element of the parts)" : ""));
    const Index p = it->second;
    if (part >= 0 && nodes) {
      bool in = false;
      for (Index o = cloud_.owner_offset[p]; o < cloud_.owner_offset[p + 1]; ++o)
        in = in || cloud_.owner_part[o] == part;
      if (!in)
        s.where.fail(key, "node " + std::to_string(id) + " is not in part '" +
                              cloud_.parts[part].name + "'");
    }
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  }
  return out;
}

std::vector<Index> Selector::select(const Selection& s) const {
  switch (s.by) {
    case Selection::By::nodes:
    case Selection::By::elements:
      return select_ids(s);
    case Selection::By::where: {
      std::vector<Index> all(cloud_.n_points()), out;
      for (Index p = 0; p < cloud_.n_points(); ++p) all[p] = p;
      const std::vector<double> v = expression_at(s.where, "where", s.expression, all);
      for (Index p = 0; p < cloud_.n_points(); ++p)
        if (v[p] != 0.0) out.push_back(p);
      if (out.empty()) s.where.fail("where", "'" + s.expression + "' selects no points");
      return out;
    }
    case Selection::By::at: {
      Index best = -1;
      double bd = std::numeric_limits<double>::max();
      for (Index p = 0; p < cloud_.n_points(); ++p) {
        if (cloud_.fictitious[p]) continue;
        const double d = (cloud_.x[p] - s.point).squaredNorm();
        if (d < bd) bd = d, best = p;
      }
      if (best < 0) s.where.fail("at", "the model has no material points");
      return {best};
    }
    case Selection::By::box: {
      std::vector<Index> out;
      for (Index p = 0; p < cloud_.n_points(); ++p) {
        const Vec3& x = cloud_.x[p];
        if ((x.array() >= s.lo.array()).all() && (x.array() <= s.hi.array()).all()) out.push_back(p);
      }
      if (out.empty()) s.where.fail("box", "selects no points");
      return out;
    }
    case Selection::By::set:
      break;
  }
  const auto& set = find_set(s.where, "set", s.set, false);
  if (set.empty()) s.where.fail("set", "set '" + s.set + "' is empty");
  return set;
}

}  // namespace pdshell
