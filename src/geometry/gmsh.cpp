#include "geometry/gmsh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <queue>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "core/error.hpp"

namespace pdshell {
namespace {

void sort_unique(std::vector<int>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace

int gmsh_corner_count(int type) {
  switch (type) {
    case 2:
    case 9:
      return 3;
    case 3:
    case 10:
    case 16:
      return 4;
    default:
      return 0;
  }
}

std::unordered_map<long long, Index> gmsh_tag_points(const GmshMesh& mesh, bool per_node,
                                                     const std::vector<std::string>& groups,
                                                     const PointCloud& cloud, Index first,
                                                     Index end, double scale,
                                                     const std::string& where) {
  std::unordered_map<long long, Index> out;
  const auto mismatch = [&] {
    throw Error(where, "internal: the points of the mesh part do not match the mesh file");
  };
  if (!per_node) {
    if (end - first != static_cast<Index>(mesh.elements.size())) mismatch();
    for (std::size_t e = 0; e < mesh.elements.size(); ++e)
      out.emplace(mesh.elements[e].tag, first + static_cast<Index>(e));
    return out;
  }
  std::vector<char> used_el(mesh.elements.size(), groups.empty());
  for (const std::string& g : groups) {
    const auto it = mesh.physical_elements.find(g);
    if (it != mesh.physical_elements.end())
      for (int e : it->second) used_el[e] = 1;
  }
  std::vector<char> used(mesh.nodes.size(), 0);
  for (std::size_t e = 0; e < mesh.elements.size(); ++e)
    if (used_el[e])
      for (int k = 0; k < gmsh_corner_count(mesh.elements[e].type); ++k)
        used[mesh.elements[e].nodes[k]] = 1;
  Index p = first;
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
    if (!used[n]) continue;
    if (p >= end || !(cloud.x[p] == scale * mesh.nodes[n])) mismatch();
    out.emplace(mesh.node_tags[n], p++);
  }
  if (p != end) mismatch();
  return out;
}

namespace {

// Centre, area, unit normal (as the corners order it) and unit tangent of each 2D element.
struct ElementGeometry {
  std::vector<Vec3> centre, normal, tangent;
  std::vector<double> area;
};

// Fills the geometry of the elements `els` (the others stay zero). Throws for zero-area elements.
ElementGeometry element_geometry(const GmshMesh& mesh, const std::vector<Vec3>& x,
                                 const std::vector<int>& els, const std::string& where) {
  const std::size_t n_el = mesh.elements.size();
  ElementGeometry g;
  g.centre.assign(n_el, Vec3::Zero());
  g.normal.assign(n_el, Vec3::Zero());
  g.tangent.assign(n_el, Vec3::Zero());
  g.area.assign(n_el, 0.0);
  for (int e : els) {
    const auto& el = mesh.elements[e];
    const int k = gmsh_corner_count(el.type);
    const Vec3 &a = x[el.nodes[0]], &b = x[el.nodes[1]], &c = x[el.nodes[2]];
    Vec3 n2 = (b - a).cross(c - a);
    double area2 = n2.norm();
    Vec3 sum = a + b + c;
    if (k == 4) {
      const Vec3& d = x[el.nodes[3]];
      const Vec3 m2 = (c - a).cross(d - a);
      n2 += m2;  // sum of the halves' area vectors: the area-weighted normal
      area2 += m2.norm();
      sum += d;
    }
    double l2 = 0.0;
    for (int i = 0; i < k; ++i)
      l2 = std::max(l2, (x[el.nodes[(i + 1) % k]] - x[el.nodes[i]]).squaredNorm());
    // Relative to the longest edge, so that the test does not depend on the mesh's units.
    if (!(area2 > 1e-12 * l2) || !(n2.norm() > 1e-12 * l2))
      throw Error(where, "element " + std::to_string(el.tag) +
                             " has zero area (collinear or coincident corners, or a folded "
                             "quadrangle)");
    g.area[e] = 0.5 * area2;
    g.centre[e] = sum / k;
    g.normal[e] = n2.normalized();
    for (int i = 0; i < k; ++i) {  // the first edge not along the normal (a collapsed corner)
      const Vec3 ed = x[el.nodes[(i + 1) % k]] - x[el.nodes[i]];
      const Vec3 t = ed - ed.dot(g.normal[e]) * g.normal[e];
      if (t.squaredNorm() > 1e-20 * l2) {
        g.tangent[e] = t.normalized();
        break;
      }
    }
  }
  return g;
}

// Orients the normals of the elements `els` consistently (see GmshPartSpec::orientation_point):
// two elements agree when their shared edge runs in opposite directions. Only edges with exactly
// two elements of `els` propagate it (a T-junction has no common orientation).
void orient_normals(const GmshMesh& mesh, const std::vector<int>& els, ElementGeometry& g,
                    const Vec3& orientation_point, const std::string& where) {
  const int n = static_cast<int>(els.size());
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, bool>>> edge_elems;
  for (int l = 0; l < n; ++l) {
    const auto& el = mesh.elements[els[l]];
    const int k = gmsh_corner_count(el.type);
    for (int i = 0; i < k; ++i) {
      const int a = el.nodes[i], b = el.nodes[(i + 1) % k];
      if (a != b) edge_elems[edge_key(a, b)].push_back({l, a < b});
    }
  }
  std::vector<std::vector<std::pair<int, bool>>> adj(n);  // (neighbour, same direction)
  for (const auto& [key, list] : edge_elems)
    if (list.size() == 2 && list[0].first != list[1].first) {
      const bool same = list[0].second == list[1].second;
      adj[list[0].first].push_back({list[1].first, same});
      adj[list[1].first].push_back({list[0].first, same});
    }
  std::vector<int> flip(n, -1), piece(n, -1);
  int n_pieces = 0;
  std::queue<int> todo;
  for (int s = 0; s < n; ++s) {
    if (flip[s] >= 0) continue;
    flip[s] = 0;
    piece[s] = n_pieces;
    todo.push(s);
    while (!todo.empty()) {
      const int e = todo.front();
      todo.pop();
      for (const auto& [f, same] : adj[e]) {
        const int want = flip[e] ^ static_cast<int>(same);
        if (flip[f] < 0) {
          flip[f] = want;
          piece[f] = n_pieces;
          todo.push(f);
        } else if (flip[f] != want) {
          throw Error(where, "the surface is not orientable (like a Moebius strip): elements " +
                                 std::to_string(mesh.elements[els[e]].tag) + " and " +
                                 std::to_string(mesh.elements[els[f]].tag) +
                                 " cannot both be made to agree with their neighbours");
        }
      }
    }
    ++n_pieces;
  }
  for (int l = 0; l < n; ++l)
    if (flip[l]) g.normal[els[l]] = -g.normal[els[l]];
  if (orientation_point.allFinite()) {
    std::vector<double> vote(n_pieces, 0.0);
    for (int l = 0; l < n; ++l) {
      const int e = els[l];
      const double s = g.normal[e].dot(g.centre[e] - orientation_point);
      vote[piece[l]] += s > 0.0 ? g.area[e] : (s < 0.0 ? -g.area[e] : 0.0);
    }
    for (int l = 0; l < n; ++l)
      if (vote[piece[l]] < 0.0) g.normal[els[l]] = -g.normal[els[l]];
  }
}

std::string group_names_2d(const GmshMesh& mesh) {
  std::string known;
  for (const auto& [name, els] : mesh.physical_elements)
    known += (known.empty() ? "" : ", ") + name;
  return known.empty() ? "(none)" : known;
}

// The elements of the 2D group `g`; an Error naming `what` and the known groups otherwise.
const std::vector<int>& group_elements(const GmshMesh& mesh, const std::string& g,
                                       const std::string& what, const std::string& where,
                                       const std::string& context = "") {
  const auto it = mesh.physical_elements.find(g);
  if (it != mesh.physical_elements.end()) return it->second;
  std::string reason = "unknown " + what + " \"" + g + "\"" + context;
  const auto d = mesh.physical_dim.find(g);
  if (d != mesh.physical_dim.end())
    reason += " (a " + std::to_string(d->second) + "D group; " + what + "s are 2D)";
  throw Error(where, reason + "; the 2D physical groups in the file: " + group_names_2d(mesh));
}

void check_reserved_names(const GmshMesh& mesh, const std::string& where) {
  const auto reserved = mesh.physical_dim.find("fictitious");
  if (reserved != mesh.physical_dim.end() && reserved->second >= 1)
    throw Error(where,
                "the physical group name \"fictitious\" is reserved (the set <part>."
                "fictitious); rename the group");
}

}  // namespace

Index add_gmsh_part(PointCloud& cloud, const GmshMesh& mesh, const GmshPartSpec& spec) {
  const std::string where = spec.file.string();
  if (!(spec.scale > 0.0) || !std::isfinite(spec.scale))
    throw Error(where, "the scale must be a positive number");
  const int n_el = static_cast<int>(mesh.elements.size());
  if (n_el == 0) throw Error(where, "the mesh has no surface elements (triangles or quadrangles)");
  check_reserved_names(mesh, where);

  std::vector<char> fict(n_el, 0);
  for (const std::string& g : spec.fictitious_groups)
    for (int e : group_elements(mesh, g, "clamped group (clamped_groups)", where)) fict[e] = 1;

  std::vector<Vec3> x(mesh.nodes.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = spec.scale * mesh.nodes[i];

  std::vector<int> all_els(n_el);
  std::iota(all_els.begin(), all_els.end(), 0);
  ElementGeometry geo = element_geometry(mesh, x, all_els, where);
  orient_normals(mesh, all_els, geo, spec.orientation_point, where);
  const std::vector<Vec3>&centre = geo.centre, &normal = geo.normal, &tangent = geo.tangent;
  const std::vector<double>& area = geo.area;

  double spacing = 0.0;
  for (int e = 0; e < n_el; ++e) spacing += std::sqrt(area[e]);
  spacing /= n_el;
  const Index part = static_cast<Index>(cloud.parts.size());
  cloud.parts.push_back(Part{spec.name, spacing, spec.horizon_factor});

  std::vector<Index> point(n_el);
  auto& all = cloud.sets[spec.name];
  auto& fict_set = cloud.sets[spec.name + ".fictitious"];
  for (int e = 0; e < n_el; ++e) {
    point[e] = cloud.add_point(centre[e], part, spec.material, area[e], spec.thickness, normal[e],
                               tangent[e], fict[e] != 0);
    (fict[e] ? fict_set : all).push_back(point[e]);
  }
  for (const auto& [g, els] : mesh.physical_elements) {
    auto& set = cloud.sets[spec.name + "." + g];
    for (int e : els) set.push_back(point[e]);
  }
  for (const auto& [g, dim] : mesh.physical_dim) {
    if (dim != 1) continue;
    std::unordered_set<std::uint64_t> on_edges;
    for (const auto& ed : mesh.physical_edges.at(g)) on_edges.insert(edge_key(ed[0], ed[1]));
    std::vector<char> on_node;
    if (on_edges.empty()) {  // no line elements: fall back to the curve's nodes
      on_node.assign(x.size(), 0);
      for (int n : mesh.physical_nodes.at(g)) on_node[n] = 1;
    }
    auto& set = cloud.sets[spec.name + "." + g];
    auto& len = cloud.edge_lengths[spec.name + "." + g];
    auto& off = cloud.edge_offsets[spec.name + "." + g];
    for (int e = 0; e < n_el; ++e) {
      if (fict[e]) continue;
      const auto& el = mesh.elements[e];
      const int k = gmsh_corner_count(el.type);
      double length = 0.0;
      Vec3 middle = Vec3::Zero();  // length-weighted middle of the element's sides on the curve
      for (int i = 0; i < k; ++i) {
        const int a = el.nodes[i], b = el.nodes[(i + 1) % k];
        if (a == b) continue;
        const bool on =
            on_node.empty() ? on_edges.count(edge_key(a, b)) > 0 : (on_node[a] && on_node[b]);
        if (!on) continue;
        const double l = (x[a] - x[b]).norm();
        length += l;
        middle += 0.5 * l * (x[a] + x[b]);
      }
      if (length > 0.0) {
        set.push_back(point[e]);
        len.push_back(length);
        off.push_back(middle / length - centre[e]);
      }
    }
  }
  return part;
}

std::vector<Index> add_gmsh_nodes(PointCloud& cloud, const GmshMesh& mesh,
                                  const GmshNodeMeshSpec& spec) {
  const std::string where = spec.file.string();
  if (!(spec.scale > 0.0) || !std::isfinite(spec.scale))
    throw Error(where, "the scale must be a positive number");
  const int n_el = static_cast<int>(mesh.elements.size());
  const int n_nodes = static_cast<int>(mesh.nodes.size());
  if (n_el == 0) throw Error(where, "the mesh has no surface elements (triangles or quadrangles)");
  check_reserved_names(mesh, where);

  const bool single = spec.parts.empty();
  std::vector<GmshNodePartSpec> parts = single ? std::vector{spec.default_part} : spec.parts;
  if (single && parts[0].name.empty()) parts[0].name = "mesh";
  const int n_parts = static_cast<int>(parts.size());
  for (int k = 0; k < n_parts; ++k) {
    const auto& ps = parts[k];
    if (ps.name.empty()) throw Error(where, "part " + std::to_string(k) + " has no name");
    if (!(ps.thickness > 0.0) || !std::isfinite(ps.thickness))
      throw Error(where, "part \"" + ps.name + "\": the thickness must be positive");
    for (int j = 0; j < k; ++j)
      if (parts[j].name == ps.name) throw Error(where, "duplicate part name \"" + ps.name + "\"");
    for (const auto& p : cloud.parts)
      if (p.name == ps.name)
        throw Error(where, "part \"" + ps.name + "\" exists already in the structure");
  }

  // The part of each element (-1: in no part) and which elements are clamped.
  std::vector<int> elem_part(n_el, -1);
  for (int k = 0; k < n_parts; ++k) {
    const auto& ps = parts[k];
    if (ps.groups.empty()) {
      if (!single)
        throw Error(where, "part \"" + ps.name + "\" lists no 2D physical groups (groups)");
      std::fill(elem_part.begin(), elem_part.end(), k);
      continue;
    }
    for (const std::string& g : ps.groups)
      for (int e : group_elements(mesh, g, "group", where, " in part \"" + ps.name + "\"")) {
        if (elem_part[e] >= 0 && elem_part[e] != k)
          throw Error(where, "element " + std::to_string(mesh.elements[e].tag) + " (group \"" + g +
                                 "\") is in both parts \"" + parts[elem_part[e]].name +
                                 "\" and \"" + ps.name + "\"; an element belongs to one part");
        elem_part[e] = k;
      }
  }
  std::vector<char> clamped(n_el, 0);
  for (const std::string& g : spec.clamped_groups)
    for (int e : group_elements(mesh, g, "clamped group (clamped_groups)", where)) {
      if (elem_part[e] < 0)
        throw Error(where, "the clamped group \"" + g +
                               "\" is in no part: list it in the groups of the part it clamps");
      clamped[e] = 1;
    }
  std::vector<std::vector<int>> part_els(n_parts);
  std::vector<int> used_els;
  for (int e = 0; e < n_el; ++e)
    if (elem_part[e] >= 0) part_els[elem_part[e]].push_back(e), used_els.push_back(e);
  for (int k = 0; k < n_parts; ++k)
    if (part_els[k].empty())
      throw Error(where, "part \"" + parts[k].name + "\" has no elements");

  std::vector<Vec3> x(n_nodes);
  for (int i = 0; i < n_nodes; ++i) x[i] = spec.scale * mesh.nodes[i];
  ElementGeometry geo = element_geometry(mesh, x, used_els, where);
  for (int k = 0; k < n_parts; ++k)  // each part on its own: its normals continue across a junction
    orient_normals(mesh, part_els[k], geo, spec.orientation_point, where);

  // One accumulator per (node, part), in element order within each part.
  struct Acc {
    int node = 0, part = 0;
    double area = 0.0, weight = 0.0;
    Vec3 normal = Vec3::Zero();
    int first_element = -1;
    bool real = false;
  };
  std::vector<Acc> accs;
  {
    std::vector<int> local(n_nodes, -1);
    for (int k = 0; k < n_parts; ++k) {
      const std::size_t begin = accs.size();
      for (int e : part_els[k]) {
        const auto& el = mesh.elements[e];
        const int nc = gmsh_corner_count(el.type);
        std::vector<int> corners(el.nodes.begin(), el.nodes.begin() + nc);
        sort_unique(corners);  // a collapsed corner counts once
        for (int nd : corners) {
          if (local[nd] < 0) {
            local[nd] = static_cast<int>(accs.size());
            accs.push_back(Acc{nd, k, 0.0, 0.0, Vec3::Zero(), e, false});
          }
          Acc& a = accs[local[nd]];
          a.area += geo.area[e] / static_cast<double>(corners.size());
          a.normal += geo.area[e] * geo.normal[e];
          a.weight += geo.area[e];
          a.real = a.real || !clamped[e];
        }
      }
      for (std::size_t i = begin; i < accs.size(); ++i) local[accs[i].node] = -1;
    }
  }
  std::stable_sort(accs.begin(), accs.end(), [](const Acc& a, const Acc& b) {
    return a.node != b.node ? a.node < b.node : a.part < b.part;
  });

  const Index part0 = static_cast<Index>(cloud.parts.size());
  std::vector<Index> added(n_parts);
  for (int k = 0; k < n_parts; ++k) {
    double spacing = 0.0;
    for (int e : part_els[k]) spacing += std::sqrt(geo.area[e]);
    spacing /= static_cast<double>(part_els[k].size());
    added[k] = part0 + k;
    cloud.parts.push_back(Part{parts[k].name, spacing, spec.horizon_factor});
  }

  // Points in node order; a node of several parts is one joint point with an owner per part.
  std::vector<Index> node_point(n_nodes, -1);
  std::vector<int> node_acc(n_nodes + 1, 0);  // node -> its accumulators (by part)
  for (const Acc& a : accs) ++node_acc[a.node + 1];
  for (int i = 0; i < n_nodes; ++i) node_acc[i + 1] += node_acc[i];
  for (std::size_t b = 0; b < accs.size();) {
    std::size_t e = b;
    bool real = false;
    while (e < accs.size() && accs[e].node == accs[b].node) real = real || accs[e].real, ++e;
    const int nd = accs[b].node;
    for (std::size_t i = b; i < e; ++i) {
      const Acc& a = accs[i];
      const GmshNodePartSpec& ps = parts[a.part];
      if (!(a.normal.norm() > 1e-6 * a.weight))
        throw Error(where, "the node at (" + std::to_string(x[nd][0]) + ", " +
                             std::to_string(x[nd][1]) + ", " + std::to_string(x[nd][2]) +
                             ") of part \"" + ps.name +
                             "\": the normals of its elements cancel (a fold); split the part "
                             "at the fold into parts of their own");
      const Vec3 n = a.normal.normalized();
      const auto& el = mesh.elements[a.first_element];
      const int nc = gmsh_corner_count(el.type);
      Vec3 t = Vec3::Zero();
      for (int c = 0; c < nc && t.squaredNorm() == 0.0; ++c) {
        const Vec3 ed = x[el.nodes[(c + 1) % nc]] - x[el.nodes[c]];
        const Vec3 tp = ed - ed.dot(n) * n;
        if (tp.squaredNorm() > 1e-20 * ed.squaredNorm() && tp.squaredNorm() > 0.0) t = tp;
      }
      if (t.squaredNorm() == 0.0) t = geo.tangent[a.first_element];
      if (i == b) {
        node_point[nd] = cloud.add_point(x[nd], added[a.part], ps.material, a.area, ps.thickness,
                                         n, t, !real);
      } else {
        cloud.owner_point.push_back(node_point[nd]);
        cloud.owner_part.push_back(added[a.part]);
        cloud.owner_material.push_back(ps.material);
        cloud.owner_area.push_back(a.area);
        cloud.owner_thickness.push_back(ps.thickness);
        cloud.owner_normal.push_back(n);
        cloud.owner_tangent.push_back(t.normalized());
      }
      const std::string& name = ps.name;
      cloud.sets[real ? name : name + ".fictitious"].push_back(node_point[nd]);
    }
    b = e;
  }
  for (int k = 0; k < n_parts; ++k) {
    cloud.sets[parts[k].name];
    cloud.sets[parts[k].name + ".fictitious"];
  }
  // Output cells: each element of a part, between its corner points (a collapsed corner makes a
  // quad a triangle), ordered so that its normal is the element's oriented normal; an element
  // with a fictitious corner is left out.
  for (int k = 0; k < n_parts; ++k)
    for (int e : part_els[k]) {
      const auto& el = mesh.elements[e];
      std::vector<Index> pts;
      bool real = true;
      for (int c = 0; c < gmsh_corner_count(el.type); ++c) {
        const Index p = node_point[el.nodes[c]];
        real = real && !cloud.fictitious[p];
        if (std::find(pts.begin(), pts.end(), p) == pts.end()) pts.push_back(p);
      }
      if (!real || pts.size() < 3) continue;
      const auto& y = cloud.x;
      const Vec3 n = pts.size() == 4 ? (y[pts[2]] - y[pts[0]]).cross(y[pts[3]] - y[pts[1]])
                                     : (y[pts[1]] - y[pts[0]]).cross(y[pts[2]] - y[pts[0]]);
      if (n.dot(geo.normal[e]) < 0.0) std::reverse(pts.begin() + 1, pts.end());
      cloud.add_cell(added[k], pts);
    }
  auto in_part = [&](int nd, int k) {
    for (int i = node_acc[nd]; i < node_acc[nd + 1]; ++i)
      if (accs[i].part == k) return true;
    return false;
  };

  // 2D groups: "<part>.G", the points of G's elements in that part (real or fictitious).
  for (const auto& [g, els] : mesh.physical_elements)
    for (int k = 0; k < n_parts; ++k) {
      std::vector<int> nodes;
      for (int e : els)
        if (elem_part[e] == k) {
          const auto& el = mesh.elements[e];
          nodes.insert(nodes.end(), el.nodes.begin(),
                       el.nodes.begin() + gmsh_corner_count(el.type));
        }
      if (nodes.empty()) continue;
      sort_unique(nodes);
      auto& set = cloud.sets[parts[k].name + "." + g];
      for (int nd : nodes) set.push_back(node_point[nd]);
    }

  // 1D groups: the real points on the curve, each with half the length of its adjacent segments.
  for (const auto& [g, dim] : mesh.physical_dim) {
    if (dim != 1) continue;
    bool name_clash = g == "all" || cloud.sets.count(g) > 0;
    for (const auto& ps : parts) name_clash = name_clash || ps.name == g;
    if (name_clash)
      throw Error(where, "the curve group name \"" + g +
                             "\" is also the name of a part or point set (or \"all\"); rename "
                             "the group");
    std::vector<std::array<int, 2>> segs;
    std::unordered_set<std::uint64_t> seen;
    auto add_seg = [&](int a, int b) {
      if (a != b && seen.insert(edge_key(a, b)).second) segs.push_back({a, b});
    };
    for (const auto& ed : mesh.physical_edges.at(g)) add_seg(ed[0], ed[1]);
    const auto& curve_nodes = mesh.physical_nodes.at(g);
    if (segs.empty()) {  // no line elements: the element edges with both nodes on the curve
      std::vector<char> on(n_nodes, 0);
      for (int nd : curve_nodes) on[nd] = 1;
      for (int e : used_els) {
        const auto& el = mesh.elements[e];
        const int nc = gmsh_corner_count(el.type);
        for (int c = 0; c < nc; ++c) {
          const int a = el.nodes[c], b = el.nodes[(c + 1) % nc];
          if (on[a] && on[b]) add_seg(a, b);
        }
      }
    }
    std::vector<int> nodes = curve_nodes;
    for (const auto& sg : segs) nodes.push_back(sg[0]), nodes.push_back(sg[1]);
    sort_unique(nodes);
    // k = -1: the part-independent set "G"; otherwise "<part>.G" (segments within the part).
    for (int k = -1; k < n_parts; ++k) {
      std::unordered_map<int, double> len;
      for (const auto& sg : segs) {
        if (k >= 0 && !(in_part(sg[0], k) && in_part(sg[1], k))) continue;
        const double h = 0.5 * (x[sg[0]] - x[sg[1]]).norm();
        len[sg[0]] += h;
        len[sg[1]] += h;
      }
      std::vector<Index> set;
      std::vector<double> lengths;
      for (int nd : nodes) {
        const Index p = node_point[nd];
        if (p < 0 || cloud.fictitious[p] || (k >= 0 && !in_part(nd, k))) continue;
        set.push_back(p);
        const auto it = len.find(nd);
        lengths.push_back(it == len.end() ? 0.0 : it->second);
      }
      if (k >= 0 && set.empty()) continue;
      const std::string name = k < 0 ? g : parts[k].name + "." + g;
      cloud.sets[name] = std::move(set);
      cloud.edge_lengths[name] = std::move(lengths);
    }
  }
  return added;
}

}  // namespace pdshell

