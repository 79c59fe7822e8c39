#include "io/case.hpp"


#include <array>
#include <functional>
#include <memory>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

#include "geometry/gmsh.hpp"
#include "geometry/parts.hpp"
#include "geometry/shapes.hpp"
#include "io/gmsh_reader.hpp"
#include "geometry/surface.hpp"
#include "loads/loads.hpp"
#include "loads/selection.hpp"
#include "core/limits.hpp"
#include "core/random.hpp"
#include "core/yaml_map.hpp"

namespace pdshell {
namespace {


// ks_default: 1 with the corrected formulation, the seed's 5/6 with `formulation: seed`.
Material read_material(YamlMap m, const std::string& name, double ks_default) {
  Material mat;
  mat.name = name;
  mat.E = m.require_double("E");
  if (!(mat.E > 0.0)) m.fail("E", "Young's modulus must be positive");
  mat.nu = m.require_double("nu");
  if (!(mat.nu < 0.5) || !(mat.nu > -1.0))
    m.fail("nu", "Poisson's ratio must satisfy -1 < nu < 0.5");
  mat.alpha = m.get_double("alpha", mat.alpha);
  mat.rho = m.get_double("rho", mat.rho);
  if (mat.rho < 0.0) m.fail("rho", "density must not be negative");
  mat.ks = m.get_double("ks", ks_default);
  if (!(mat.ks > 0.0)) m.fail("ks", "shear correction factor must be positive");
  mat.Gc = m.get_double("Gc", mat.Gc);
  if (m.has("KIc")) {
    if (mat.Gc != 0.0) m.fail("KIc", "give either Gc or KIc, not both");
    const double K = m.require_double("KIc");
    if (!(K > 0.0)) m.fail("KIc", "fracture toughness must be positive");
    mat.Gc = K * K / mat.E;  // plane stress: Gc = KIc² / E
  }
  if (mat.Gc < 0.0) m.fail("Gc", "must not be negative");
  m.finish();
  return mat;
}


struct Reader {
  CaseSpec& c;
  std::string file;
  std::map<std::string, Index> material_ids;
  double default_m = kDefaultHorizonFactor;

  Index material_of(YamlMap& part) {
    YAML::Node mn = part.raw("material");
    if (mn && mn.IsMap()) {
      c.materials.push_back(
          read_material(YamlMap(mn, file, part.path() + ".material"), part.path() + ".material",
                        ks_default()));
      return static_cast<Index>(c.materials.size() - 1);
    }
    if (mn && mn.IsScalar()) {
      auto it = material_ids.find(mn.Scalar());
      if (it == material_ids.end()) {
        std::vector<std::string> names;
        for (auto& [k, v] : material_ids) names.push_back(k);
        part.fail("material", "no material named '" + mn.Scalar() + "' (known: " + join_names(names) + ")");
      }
      return it->second;
    }
    if (material_ids.count("default")) return material_ids["default"];
    part.fail("material", "missing material: give one here, or a top-level 'material:' section");
  }

  std::filesystem::path base_dir;  // relative file names in the case are relative to its folder

  // The parts as read (geometry/parts.hpp), built in order by build_case; their names so far.
  std::vector<PartPlan> plans{};
  std::vector<std::string> part_names{};
  // Mesh parts get id maps (a second read of the file) only when the case selects by id.
  bool want_ids = false;

  static std::vector<int> parse_dofs(YamlMap& m, const std::string& key) {
    std::vector<int> ids;
    for (const auto& d : m.get_string_list(key)) {
      if (d == "all") {
        for (int i = 0; i < kDofsPerPoint; ++i) ids.push_back(i);
        continue;
      }
      int id = -1;
      for (int i = 0; i < kDofsPerPoint; ++i)
        if (d == kDofNames[i]) id = i;
      if (id < 0) m.fail(key, "unknown DOF '" + d + "' (known: ux, uy, uz, rx, ry, rz, all)");
      ids.push_back(id);
    }
    if (ids.empty()) m.fail(key, "missing: list the DOFs to fix (ux uy uz rx ry rz, or all)");
    return ids;
  }

  // A grid of a x b points whose count does not fit the point indices is refused here, before
  // the surface is built (which checks its memory with the layers).
  void check_grid(YamlMap& g, double a, double b) const {
    if (a * b <= 2147483647.0) return;
    check_memory(g.where(""), estimate_memory(std::int64_t(std::min(a * b, 9e18)),
                                              estimate_bonds(a * b, default_m)), SolverMemory::none, "");
  }

  // Counts along two directions: `na`, `nb` keys or a `spacing` (m) over lengths la, lb.
  std::pair<int, int> counts(YamlMap& g, const char* na, const char* nb, double la,
                                    double lb) {
    if (g.has("spacing")) {
      const double sp = g.require_double("spacing");
      if (!(sp > 0.0)) g.fail("spacing", "must be positive");
      if (g.has(na) || g.has(nb))
        g.fail("spacing", std::string("give either spacing or ") + na + "/" + nb + ", not both");
      const double a = std::max(1.0, std::round(la / sp)), b = std::max(1.0, std::round(lb / sp));
      check_grid(g, a, b);
      return {static_cast<int>(a), static_cast<int>(b)};
    }
    const long a = g.require_int(na), b = g.require_int(nb);
    if (a < 1) g.fail(na, "must be at least 1");
    if (b < 1) g.fail(nb, "must be at least 1");
    check_grid(g, double(a), double(b));
    return {static_cast<int>(a), static_cast<int>(b)};
  }

  static std::pair<double, double> range(YamlMap& g, const std::string& key,
                                         std::pair<double, double> def, bool required) {
    if (!g.has(key)) {
      if (required) g.fail(key, "missing required key (a range [from, to])");
      return def;
    }
    YAML::Node n = g.raw(key);
    if (!n.IsSequence() || n.size() != 2) g.fail(key, "expected a range [from, to]");
    const double a = YamlMap::to_double(n[0], g.where(key)), b = YamlMap::to_double(n[1], g.where(key));
    if (!(b > a)) g.fail(key, "the range must increase ([from, to] with to > from)");
    return {a, b};
  }

  // Three muParser expressions of a shape (geometry/shapes.hpp): read from `keys`, checked by
  // making the shape's surface (`make`), which compiles them.
  static void expression_shape(YamlMap& g, const std::array<std::string, 3>& keys,
                               std::array<std::string, 3>& exprs,
                               const std::function<void()>& make) {
    for (int c = 0; c < 3; ++c) exprs[c] = g.require_string(keys[c]);
    try {
      make();
    } catch (const ExpressionError& e) {
      g.fail(keys[e.which], "cannot evaluate '" + exprs[e.which] + "': " + e.what());
    }
  }

  // A thickness (loads/loads.hpp): a number (m) or {mean, distribution: uniform | normal,
  // spread | std, seed}.
  Thickness read_thickness(YamlMap& part, const std::string& key) {
    Thickness t;
    YAML::Node n = part.raw(key);
    if (!n || !n.IsMap()) {
      t.mean = part.require_double(key);
      if (!(t.mean > 0.0)) part.fail(key, "thickness must be positive");
      return t;
    }
    YamlMap m(n, file, part.path().empty() ? key : part.path() + "." + key);
    t.random = true;
    t.mean = m.require_double("mean");
    if (!(t.mean > 0.0)) m.fail("mean", "thickness must be positive (m)");
    const std::string d = m.get_string("distribution", "uniform");
    if (d != "uniform" && d != "normal")
      m.fail("distribution", "unknown distribution '" + d + "' (known: uniform, normal)");
    t.normal = d == "normal";
    const char* wkey = t.normal ? "std" : "spread";
    if (m.has(t.normal ? "spread" : "std"))
      m.fail(t.normal ? "spread" : "std", std::string("a ") + d + " distribution takes '" +
                                              wkey + "'");
    t.spread = m.require_double(wkey);
    if (!(t.spread >= 0.0)) m.fail(wkey, "must not be negative (m)");
    if (!(t.mean - (t.normal ? 3.0 : 1.0) * t.spread > 0.0))
      m.fail(wkey, t.normal ? "mean - 3 std must be positive (draws are truncated at ±3 std)"
                            : "mean - spread must be positive (thickness is positive)");
    const long seed = m.get_int("seed", 1);
    if (seed < 0) m.fail("seed", "must not be negative");
    t.seed = static_cast<std::uint64_t>(seed);
    t.gen.seed(t.seed);
    m.finish();
    return t;
  }

  // A Gmsh surface mesh: `points: elements` (default) makes one material point per element;
  // 2D physical groups listed in `clamped_groups` become fictitious points with all DOFs fixed.
  // `points: nodes` makes one point per node, and with `parts: [{name, groups, thickness,
  // material}]` several parts joined at their shared nodes (add_gmsh_nodes). `sp.thickness` is
  // 0 and `sp.material` -1 where the enclosing part gives none (allowed with `parts` only).
  void read_mesh_part(YamlMap& part, YamlMap& g, const SurfaceSpec& sp) {
    PartPlan plan;
    plan.mesh = true;
    plan.where = part.where("geometry");
    const std::string points = g.get_string("points", "elements");
    if (points != "elements" && points != "nodes")
      g.fail("points", "unknown value '" + points + "' (known: elements, nodes)");
    std::filesystem::path f = g.require_string("file");
    if (f.is_relative()) f = base_dir / f;
    const double scale = g.get_double("scale", 1.0);
    if (!(scale > 0.0)) g.fail("scale", "must be positive");
    const Vec3 orientation = g.has("orientation_point")
                                 ? g.require_vec3("orientation_point")
                                 : Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    const std::vector<std::string> clamped = g.get_string_list("clamped_groups");
    if (part.has("clamped") || part.has("supports"))
      part.fail("clamped", "a mesh part is clamped by geometry.clamped_groups (2D physical "
                           "groups of fictitious elements or nodes)");
    const double hs_all = part.get_double("horizon_spacing", 0.0);
    std::vector<std::string>& id_groups = plan.id_groups;  // the parts' groups, for the id maps
    std::vector<double>& spacing_of = plan.spacing_of;  // per part: horizon_spacing (0: automatic)
    plan.per_node = points == "nodes";
    plan.clamped = clamped;
    plan.file_where = g.where("file");
    plan.clamped_where = g.where("clamped_groups");
    plan.want_ids = want_ids;
    if (points == "elements") {
      if (g.has("parts"))
        g.fail("parts", "a mesh of several parts needs 'points: nodes' (parts join at nodes)");
      g.finish();
      GmshPartSpec& ms = plan.elements;
      ms.name = sp.name;
      ms.thickness = sp.thickness;
      ms.material = sp.material;
      ms.horizon_factor = sp.horizon_factor;
      ms.file = f;
      ms.scale = scale;
      ms.orientation_point = orientation;
      ms.fictitious_groups = clamped;
      try {
        plan.data = read_gmsh(f);
      } catch (const Error& e) {
        throw Error(g.where("file") + " (" + e.where() + ")", e.reason());
      }
      spacing_of.push_back(hs_all);
      part_names.push_back(sp.name);
    } else {
      GmshNodeMeshSpec& ns = plan.nodes;
      ns.file = f;
      ns.scale = scale;
      ns.horizon_factor = sp.horizon_factor;
      ns.orientation_point = orientation;
      ns.clamped_groups = clamped;
      ns.default_part = GmshNodePartSpec{sp.name, {}, sp.thickness, sp.material};
      YAML::Node list = g.raw("parts");
      if (list && !list.IsNull()) {
        if (!list.IsSequence() || list.size() == 0)
          g.fail("parts", "expected a list of {name, groups, thickness, material}");
        for (std::size_t i = 0; i < list.size(); ++i) {
          YamlMap m(list[i], file, g.path() + ".parts." + std::to_string(i));
          GmshNodePartSpec ps;
          ps.name = m.require_string("name");
          for (const auto& name : part_names)
            if (name == ps.name) m.fail("name", "duplicate part name '" + ps.name + "'");
          for (const auto& q : ns.parts)
            if (q.name == ps.name) m.fail("name", "duplicate part name '" + ps.name + "'");
          ps.groups = m.get_string_list("groups");
          if (ps.groups.empty()) m.fail("groups", "missing: the 2D physical groups of this part");
          if (m.has("thickness") || !(sp.thickness > 0.0)) {
            ps.thickness = m.require_double("thickness");
            if (!(ps.thickness > 0.0)) m.fail("thickness", "thickness must be positive");
          } else {
            ps.thickness = sp.thickness;
          }
          if (m.has("material")) {
            ps.material = material_of(m);
          } else {
            if (sp.material < 0)
              m.fail("material", "missing material: give one here, in the enclosing part, or a "
                                 "top-level 'material:' section");
            ps.material = sp.material;
          }
          const double hs = m.get_double("horizon_spacing", hs_all);
          if (hs < 0.0) m.fail("horizon_spacing", "must be positive");
          spacing_of.push_back(hs);
          m.finish();
          id_groups.insert(id_groups.end(), ps.groups.begin(), ps.groups.end());
          ns.parts.push_back(std::move(ps));
        }
        for (const auto& ps : ns.parts) part_names.push_back(ps.name);
      } else {
        spacing_of.push_back(hs_all);
        part_names.push_back(sp.name);
      }
      g.finish();
      try {
        plan.data = read_gmsh(f);
      } catch (const Error& e) {
        throw Error(g.where("file") + " (" + e.where() + ")", e.reason());
      }
    }
    plan.file_given = g.get_string("file", "");
    plans.push_back(std::move(plan));
    part.finish();
  }

  // A part whose geometry is a mesh of several parts (`points: nodes` with `parts`): there the
  // enclosing part's thickness and material are only defaults of the entries.
  static bool is_multi_part_mesh(YamlMap& part) {
    const YAML::Node g = part.raw("geometry");
    if (!g || !g.IsMap()) return false;
    const YAML::Node type = g["type"], parts = g["parts"];
    return type && type.IsScalar() && type.Scalar() == "mesh" && parts && !parts.IsNull();
  }

  void read_part(YamlMap part, const std::string& default_name) {
    SurfaceSpec sp;
    sp.name = part.get_string("name", default_name);
    const bool multi = is_multi_part_mesh(part);
    if (multi && !part.has("material") && !material_ids.count("default"))
      sp.material = -1;  // each entry of geometry.parts gives its own
    else
      sp.material = material_of(part);
    Thickness thick;
    if (!multi || part.has("thickness")) {
      thick = read_thickness(part, "thickness");
      sp.thickness = thick.mean;
      const YAML::Node g = part.raw("geometry");
      if (thick.random && g && g.IsMap() && g["type"] && g["type"].Scalar() == "mesh")
        part.fail("thickness", "a random thickness is not available for mesh parts (use a "
                               "region with a random thickness)");
    } else {
      sp.thickness = 0.0;  // each entry of geometry.parts gives its own
    }
    sp.horizon_factor = part.get_double("horizon_factor", default_m);
    if (!(sp.horizon_factor >= 1.0))
      part.fail("horizon_factor", "horizon factor m must be >= 1 (the horizon must not be smaller "
                                  "than the spacing)");
    for (const auto& name : part_names)
      if (name == sp.name && !multi) part.fail("name", "duplicate part name '" + sp.name + "'");

    const double horizon_spacing = part.get_double("horizon_spacing", 0.0);
    if (horizon_spacing < 0.0) part.fail("horizon_spacing", "must be positive");
    YamlMap g = part.require_map("geometry");
    static const std::vector<std::string> types = {"plate", "cylinder_panel", "revolution",
                                                   "parametric", "mesh"};
    const std::string type = g.get_string("type", "plate");
    if (type == "mesh") {
      read_mesh_part(part, g, sp);
      return;
    }
    // The reader validates each shape's keys; geometry/shapes.cpp makes the patch.
    if (type == "plate") {
      PlateShape ps;
      const double L = ps.length = g.require_double("length"), W = ps.width = g.require_double("width");
      if (!(L > 0.0)) g.fail("length", "must be positive");
      if (!(W > 0.0)) g.fail("width", "must be positive");
      std::tie(ps.nx, ps.ny) = counts(g, "nx", "ny", L, W);
      ps.origin = g.get_vec3("origin", Vec3::Zero());
      ps.axis1 = g.get_vec3("axis1", Vec3::UnitX()), ps.axis2 = g.get_vec3("axis2", Vec3::UnitY());
      const Vec3 &a1 = ps.axis1, &a2 = ps.axis2;
      if (a1.norm() == 0.0) g.fail("axis1", "must not be zero");
      if (a1.cross(a2).norm() < 1e-9 * a1.norm() * a2.norm())
        g.fail("axis2", "must not be parallel to axis1");
      const double ratio = (L / ps.nx) / (W / ps.ny);
      if (ratio > 1.5 || ratio < 1.0 / 1.5)
        g.fail("nx", "the spacings along the two axes differ by more than 1.5x; the horizon "
                     "needs a near-square grid");
      // Edges that carry a row of points on the edge itself (to join another part there).
      const auto rows = g.get_string_list("edge_rows");
      auto has_row = [&](const char* e) { return std::find(rows.begin(), rows.end(), e) != rows.end(); };
      for (const auto& e : rows)
        if (e != "left" && e != "right" && e != "bottom" && e != "top")
          g.fail("edge_rows", "no edge '" + e + "' (known: left, right, bottom, top)");
      if (has_row("left") && has_row("right")) g.fail("edge_rows", "left and right exclude each other");
      if (has_row("bottom") && has_row("top")) g.fail("edge_rows", "bottom and top exclude each other");
      ps.row_s = has_row("left") ? 1 : has_row("right") ? -1 : 0;
      ps.row_t = has_row("bottom") ? 1 : has_row("top") ? -1 : 0;
      plate_surface(ps, sp);
    } else if (type == "cylinder_panel") {
      CylinderPanelShape cs;
      const double R = cs.radius = g.require_double("radius"), L = cs.length = g.require_double("length");
      if (!(R > 0.0)) g.fail("radius", "must be positive");
      if (!(L > 0.0)) g.fail("length", "must be positive");
      const auto ang = range(g, "angle", {0, 360}, true);
      cs.angle0 = ang.first, cs.angle1 = ang.second;
      const double a0 = ang.first * kDegree, a1 = ang.second * kDegree;
      if (ang.second - ang.first > 360.0 + 1e-9) g.fail("angle", "spans more than 360 degrees");
      std::tie(cs.n_axial, cs.n_hoop) = counts(g, "n_axial", "n_hoop", L, R * (a1 - a0));
      cs.origin = g.get_vec3("origin", Vec3::Zero());
      cs.axis = g.get_vec3("axis", Vec3::UnitX());
      const Vec3 ax = cs.axis.normalized();
      cs.reference = g.get_vec3("reference", Vec3::UnitY());
      if ((cs.reference - cs.reference.dot(ax) * ax).norm() < 1e-9)
        g.fail("reference", "must not be parallel to the axis");
      const std::string normal = g.get_string("normal", "outward");
      if (normal != "outward" && normal != "inward")
        g.fail("normal", "expected outward or inward");
      cs.outward = normal == "outward";
      cylinder_panel_surface(cs, sp);
    } else if (type == "revolution") {
      RevolutionShape rs;
      const auto tr = range(g, "t", {0, 1}, true);
      const auto ph = range(g, "phi", {0, 360}, false);
      std::array<std::string, 3> exprs;  // r, z (and r again: the map's third component)
      std::tie(rs.n_phi, rs.n_t) = counts(g, "n_phi", "n_t", 1.0, 1.0);
      rs.phi0 = ph.first, rs.phi1 = ph.second, rs.t0 = tr.first, rs.t1 = tr.second;
      rs.flip_normal = g.get_bool("flip_normal", false);
      expression_shape(g, {"r", "z", "r"}, exprs, [&] {
        rs.r = exprs[0], rs.z = exprs[1];
        revolution_surface(rs, sp);
      });
    } else if (type == "parametric") {
      ParametricShape ms;
      const auto sr = range(g, "s", {0, 1}, true), tr = range(g, "t", {0, 1}, true);
      for (int c = 0; c < 3; ++c) ms.xyz[c] = g.require_string(std::string(1, "xyz"[c]));
      std::tie(ms.ns, ms.nt) = counts(g, "ns", "nt", 1.0, 1.0);
      ms.s0 = sr.first, ms.s1 = sr.second, ms.t0 = tr.first, ms.t1 = tr.second;
      ms.closed_s = g.get_bool("closed_s", false);
      ms.closed_t = g.get_bool("closed_t", false);
      ms.flip_normal = g.get_bool("flip_normal", false);
      expression_shape(g, {"x", "y", "z"}, ms.xyz, [&] { parametric_surface(ms, sp); });
    } else {
      g.fail("type", "unknown geometry type '" + type + "' (known: " + join_names(types) + ")");
    }
    g.finish();
    if (const double hs = part.get_double("horizon_spacing", 0.0); hs != 0.0) {
      if (!(hs > 0.0)) part.fail("horizon_spacing", "must be positive");
      sp.spacing = hs;
    }

    const std::vector<std::string> edges(sp.edge_names.begin(), sp.edge_names.end());
    auto check_edge = [&](const std::string& key, const std::string& e) {
      if (std::find(edges.begin(), edges.end(), e) == edges.end())
        part.fail(key, "no edge '" + e + "' (known: " + join_names(edges) + ")");
      const int k = static_cast<int>(std::find(edges.begin(), edges.end(), e) - edges.begin());
      if ((k < 2 && sp.closed_s) || (k >= 2 && sp.closed_t))
        part.fail(key, "edge '" + e + "' lies in a closed direction (full revolution)");
    };
    // A clamped edge: mirrored layers, every DOF antisymmetric (the corrected formulation), or
    // the seed's fixed layers.
    for (const auto& e : part.get_string_list("clamped")) {
      check_edge("clamped", e);
      sp.supports.push_back({e, {0, 1, 2, 3, 4, 5}, !seed});
    }
    YAML::Node sup = part.raw("supports");
    if (sup && !sup.IsNull()) {
      if (!sup.IsSequence()) part.fail("supports", "expected a list of {edge, dofs}");
      for (std::size_t i = 0; i < sup.size(); ++i) {
        YamlMap m(sup[i], file, part.path() + ".supports." + std::to_string(i));
        const std::string e = m.require_string("edge");
        check_edge("supports", e);
        if (m.has("dofs") == m.has("mirror"))
          m.fail("", "give either dofs (fixed layers) or mirror (mirrored layers: the DOFs that "
                     "are antisymmetric about the edge)");
        if (m.has("dofs"))
          sp.supports.push_back({e, parse_dofs(m, "dofs"), false});
        else
          sp.supports.push_back({e, parse_dofs(m, "mirror"), true});
        m.finish();
      }
    }
    for (std::size_t i = 0; i < sp.supports.size(); ++i)
      for (std::size_t k = 0; k < i; ++k)
        if (sp.supports[i].edge == sp.supports[k].edge)
          part.fail("supports", "edge '" + sp.supports[i].edge + "' has two supports");
    PartPlan plan;
    plan.where = part.where("geometry");
    plan.surface = std::move(sp);
    plan.thickness = thick;
    part_names.push_back(plan.surface.name);
    plans.push_back(std::move(plan));
    part.finish();
  }

  // A selection as the entry gives it: one of set, at, box, where, nodes, elements (`set`
  // defaults to `default_set`); `with_part`: the entry may restrict it to a part (`part`),
  // which a selection by mesh ids always may.
  Selection read_selection(YamlMap& m, const std::string& default_set, bool with_part = false) {
    Selection s;
    s.where = m.here();
    const int given = m.has("set") + m.has("at") + m.has("box") + m.has("where") +
                      m.has("nodes") + m.has("elements");
    if (given > 1) m.fail("", "give only one of set, at, box, where, nodes, elements");
    for (const char* key : {"nodes", "elements"}) {
      if (!m.has(key)) continue;
      const bool nodes = std::string(key) == "nodes";
      const char* what = nodes ? "node" : "element";
      s.by = nodes ? Selection::By::nodes : Selection::By::elements;
      if (m.has("part")) s.has_part = true, s.part = m.require_string("part");
      const YAML::Node list = m.raw(key);
      std::vector<YAML::Node> items;
      if (list.IsScalar()) items.push_back(list);
      if (list.IsSequence())
        for (const auto& n : list) items.push_back(n);
      if (items.empty())
        m.fail(key, std::string("expected a list of ") + what + " ids (the mesh file's tags)");
      for (const YAML::Node& n : items) {
        long long id = 0;
        if (!n.IsScalar() || !YAML::convert<long long>::decode(n, id))
          m.fail(key, std::string("expected integer ") + what + " ids, found '" +
                          (n.IsScalar() ? n.Scalar() : std::string("a list or map")) + "'");
        s.ids.push_back(id);
      }
      return s;
    }
    if (with_part && m.has("part")) s.has_part = true, s.part = m.require_string("part");
    if (m.has("where")) {
      s.by = Selection::By::where;
      s.expression = m.require_string("where");
      return s;
    }
    if (m.has("at")) {
      s.by = Selection::By::at;
      s.point = m.require_vec3("at");
      return s;
    }
    if (m.has("box")) {
      YAML::Node b = m.raw("box");
      if (!b.IsSequence() || b.size() != 2 || !b[0].IsSequence() || b[0].size() != 3 ||
          !b[1].IsSequence() || b[1].size() != 3)
        m.fail("box", "expected [[xmin, ymin, zmin], [xmax, ymax, zmax]]");
      s.by = Selection::By::box;
      for (int i = 0; i < 3; ++i) {
        s.lo[i] = YamlMap::to_double(b[0][i], m.where("box"));
        s.hi[i] = YamlMap::to_double(b[1][i], m.where("box"));
      }
      return s;
    }
    s.set_given = m.has("set");
    s.set = m.get_string("set", default_set);
    if (s.set.empty()) m.fail("set", "missing: give set, at or box");
    return s;
  }

  // Loads, constraints, regions, temperatures, initial velocities: read into specs here,
  // resolved by loads/loads.hpp in build_case (in the order documented there).
  std::vector<LoadSpec> loads{};
  std::vector<ConstraintSpec> constraints{};
  std::vector<RegionSpec> regions{};
  std::vector<VelocitySpec> velocities{};

  void read_history_of(YamlMap& m, bool& has, History& h) {
    has = m.has("history");
    if (has) read_history(m, h);
  }

  void read_load(YamlMap m) {
    static const std::vector<std::string> types = {"edge_load", "pressure", "point_force",
                                                   "body_force", "gravity", "fluid_inertia"};
    LoadSpec l;
    l.where = m.here();
    const std::string type = m.require_string("type");
    read_history_of(m, l.has_history, l.history);
    if (type == "edge_load") {
      l.kind = LoadSpec::Kind::edge_load;
      l.edge = m.require_string("edge");
      l.vector = m.require_vec3("force_per_length");
      // Where the line load acts: on the edge line (the corrected formulation's default: a point
      // of an edge row lies half a cell inside, so it also gets the moment of the load about it,
      // its bending part — the drilling part is left out) or on the edge row's points (the seed).
      const std::string at = m.get_string("acts_at", seed ? "row" : "edge");
      if (at != "edge" && at != "row")
        m.fail("acts_at", "must be 'edge' (the line load acts on the edge line) or 'row' (on the "
                          "edge row's points), not '" + at + "'");
      l.acts_at_edge = at == "edge";
      // The in-plane part on a flat part's generated edge (`in_plane: consistent`, the corrected
      // formulation's default): distributed as the boundary forces of the uniform membrane state
      // it induces, once the model is built (solver/edge_loads.hpp); `row`: on the edge row.
      const std::string in_plane = m.get_string("in_plane", seed ? "row" : "consistent");
      if (in_plane != "consistent" && in_plane != "row")
        m.fail("in_plane", "must be 'consistent' (the boundary forces of the uniform membrane "
                           "state) or 'row' (on the edge row's points), not '" + in_plane + "'");
      l.in_plane_consistent = in_plane == "consistent";
    } else if (type == "pressure") {
      l.kind = LoadSpec::Kind::pressure;
      l.value = m.require_double("value");
      l.selection = read_selection(m, "all", true);
    } else if (type == "body_force") {
      l.kind = LoadSpec::Kind::body_force;
      l.vector = m.require_vec3("value");
      l.selection = read_selection(m, "all");
    } else if (type == "gravity") {
      l.kind = LoadSpec::Kind::gravity;
      l.vector = m.require_vec3("acceleration");  // [m/s²]
      l.selection = read_selection(m, "all");
    } else if (type == "fluid_inertia") {
      l.kind = LoadSpec::Kind::fluid_inertia;
      l.value = m.require_double("density");  // [kg/m³]
      if (!(l.value > 0.0)) m.fail("density", "fluid density must be positive (kg/m^3)");
      l.vector = m.require_vec3("acceleration");  // [m/s²]
      if (!(l.vector.norm() > 0.0)) m.fail("acceleration", "must not be zero (m/s^2)");
      l.selection = read_selection(m, "all");
    } else if (type == "point_force") {
      l.kind = LoadSpec::Kind::point_force;
      l.vector = m.get_vec3("force", Vec3::Zero());
      l.moment = m.get_vec3("moment", Vec3::Zero());
      if (!m.has("force") && !m.has("moment")) m.fail("force", "give force and/or moment");
      l.selection = read_selection(m, "");
    } else {
      m.fail("type", "unknown load type '" + type + "' (known: " + join_names(types) + ")");
    }
    m.finish();
    loads.push_back(std::move(l));
  }

  void read_constraint(YamlMap m) {
    ConstraintSpec cs;
    cs.where = m.here();
    cs.selection = read_selection(m, "");
    cs.dofs = parse_dofs(m, "dofs");
    cs.value = m.get_double("value", 0.0);
    read_history_of(m, cs.has_history, cs.history);
    m.finish();
    constraints.push_back(std::move(cs));
  }

  // A region: thickness, thickness_factor, material and/or breakable: false on the owners of
  // the selected points (of one part with `part`).
  void read_region(YamlMap m) {
    RegionSpec rs;
    rs.where = m.here();
    rs.selection = read_selection(m, "", true);
    const bool has_h = m.has("thickness"), has_f = m.has("thickness_factor");
    if (has_h && has_f) m.fail("thickness_factor", "give thickness or thickness_factor, not both");
    rs.has_thickness = has_h;
    if (has_h) rs.thickness = read_thickness(m, "thickness");
    rs.thickness_factor = has_f ? m.require_double("thickness_factor") : 1.0;
    if (has_f && !(rs.thickness_factor > 0.0)) m.fail("thickness_factor", "must be positive");
    if (m.has("material")) {
      const std::string name = m.require_string("material");
      if (!material_ids.count(name)) m.fail("material", "no material named '" + name + "'");
      rs.material = material_ids.at(name);
    }
    rs.no_fail = !m.get_bool("breakable", true);
    if (!has_h && !has_f && rs.material < 0 && !rs.no_fail)
      m.fail("", "give thickness, thickness_factor, material or breakable: false");
    m.finish();
    regions.push_back(std::move(rs));
  }

  // `temperature`: a number (K), one entry {value | expression, selection, history,
  // interpolation} or a list of them; the entries add up. `timed` is set when one has a history.
  std::vector<TemperatureSpec> read_temperature(YAML::Node n, YamlMap& root, bool& timed) {
    std::vector<TemperatureSpec> specs;
    timed = false;
    if (!n || n.IsNull()) return specs;
    if (n.IsScalar()) {
      TemperatureSpec t;
      t.where = {file, "temperature"};
      t.value = YamlMap::to_double(n, root.where("temperature"));
      specs.push_back(std::move(t));
      return specs;
    }
    auto entry = [&](YamlMap m) {
      TemperatureSpec t;
      t.where = m.here();
      if (m.has("value") == m.has("expression"))
        m.fail("", "give exactly one of value (K) or expression (of x, y, z in m)");
      t.selected = m.has("set") || m.has("at") || m.has("box") || m.has("where") ||
                   m.has("nodes") || m.has("elements");
      if (t.selected) t.selection = read_selection(m, "");
      t.has_value = m.has("value");
      if (t.has_value)
        t.value = m.require_double("value");
      else
        t.expression = m.require_string("expression");
      read_history(m, t.history);
      if (!t.history.empty()) timed = true;
      const std::string interp = m.get_string("interpolation", "linear");
      if (interp != "linear" && interp != "step")
        m.fail("interpolation", "unknown interpolation '" + interp + "' (known: linear, step)");
      if (m.has("interpolation") && t.history.empty())
        m.fail("interpolation", "needs a history");
      t.step = interp == "step";
      m.finish();
      specs.push_back(std::move(t));
    };
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i)
        entry(YamlMap(n[i], file, "temperature." + std::to_string(i)));
    } else {
      entry(YamlMap(n, file, "temperature"));
    }
    return specs;
  }
  bool seed = false;  // model.formulation: seed (the seed's defaults, docs/model.md §12)
  double ks_default() const { return seed ? 5.0 / 6.0 : 1.0; }
};

}  // namespace

void OutputSettings::read(YamlMap& out) {
  dir = out.get_string("dir", dir.string());
  plots = out.get_bool("plots", plots);
  vtu = out.get_bool("vtu", vtu);
  series_every = static_cast<int>(out.get_int("series_every", series_every));
  if (series_every < 0) out.fail("series_every", "must not be negative (0: automatic)");
  damage_range = out.get_double("damage_range", damage_range);
  if (!(damage_range > 0.0 && damage_range <= 1.0)) out.fail("damage_range", "must be in (0, 1]");
  if (YAML::Node sn = out.raw("snapshots"); sn && !sn.IsNull()) {
    if (!sn.IsSequence()) out.fail("snapshots", "expected a list of times");
    for (std::size_t i = 0; i < sn.size(); ++i)
      snapshots.push_back(YamlMap::to_double(sn[i], out.where("snapshots")));
    if (!std::is_sorted(snapshots.begin(), snapshots.end()))
      out.fail("snapshots", "times must increase");
  }
  probe_every = out.get_int("probe_every", probe_every);
  if (probe_every < 1) out.fail("probe_every", "must be at least 1 (steps)");
}

namespace {

// Whether any map in the case has a key `nodes` or `elements` with a list (or number) as value:
// a selection by mesh ids, for which the mesh parts keep their tag maps.
bool selects_ids(const YAML::Node& n) {
  if (n.IsSequence())
    for (const auto& v : n)
      if (selects_ids(v)) return true;
  if (!n.IsMap()) return false;
  for (const auto& kv : n) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if ((k == "nodes" || k == "elements") && !kv.second.IsMap()) return true;
    if (selects_ids(kv.second)) return true;
  }
  return false;
}

CaseSpec read_spec(YAML::Node doc, const std::string& file, const std::filesystem::path& path,
                   const std::vector<std::string>& overrides) {
  if (!doc || !doc.IsMap()) throw Error(file, "expected a YAML map of sections at the top level");
  for (const auto& o : overrides) apply_override(doc, o, file);
  CaseSpec c;
  c.file = path;
  c.where_file = file;
  Reader r{c, file, {}, kDefaultHorizonFactor,
           path.has_parent_path() ? path.parent_path() : ".", {}, {}, false};
  r.want_ids = selects_ids(doc);
  YamlMap root(doc, file, "");

  std::string default_name = path.stem().string();
  if (default_name == "case" && path.has_parent_path())
    default_name = std::filesystem::absolute(path).parent_path().filename().string();
  c.name = root.get_string("name", default_name);
  root.get_string("description", "");

  ModelSection model;
  YamlMap model_map = root.get_map("model");
  model.read(model_map);
  r.default_m = model.horizon_factor;
  r.seed = model.seed();

  if (root.has("material")) {
    c.materials.push_back(read_material(root.require_map("material"), "default", r.ks_default()));
    r.material_ids["default"] = 0;
  }
  if (root.has("materials")) {
    YamlMap mats = root.require_map("materials");
    for (const auto& kv : doc["materials"]) {
      const std::string name = kv.first.as<std::string>();
      c.materials.push_back(read_material(mats.require_map(name), name, r.ks_default()));
      r.material_ids[name] = static_cast<Index>(c.materials.size() - 1);
    }
    mats.finish();
  }

  const bool has_shell = root.has("shell"), has_parts = root.has("parts");
  if (has_shell == has_parts)
    root.fail(has_shell ? "parts" : "shell",
              has_shell ? "give either 'shell' (one part) or 'parts' (a list), not both"
                        : "missing required section 'shell' (one part) or 'parts' (a list)");
  if (has_shell) {
    r.read_part(root.require_map("shell"), "shell");
  } else {
    YAML::Node parts = root.raw("parts");
    if (!parts.IsSequence() || parts.size() == 0) root.fail("parts", "expected a list of parts");
    for (std::size_t i = 0; i < parts.size(); ++i)
      r.read_part(YamlMap(parts[i], file, "parts." + std::to_string(i)),
                  "part" + std::to_string(i));
  }
  // The entries that act on the points: read into specs, then resolved (loads/loads.hpp).
  if (YAML::Node rg = root.raw("regions"); rg && !rg.IsNull()) {
    if (!rg.IsSequence()) root.fail("regions", "expected a list of {set|at|box|where, thickness}");
    for (std::size_t i = 0; i < rg.size(); ++i)
      r.read_region(YamlMap(rg[i], file, "regions." + std::to_string(i)));
  }
  bool timed_temperature = false;
  c.temperatures = r.read_temperature(root.raw("temperature"), root, timed_temperature);
  if (YAML::Node cr = root.raw("cracks"); cr && !cr.IsNull()) {
    if (!cr.IsSequence()) root.fail("cracks", "expected a list of {from: [x, y, z], to: [x, y, z]}");
    for (std::size_t i = 0; i < cr.size(); ++i) {
      YamlMap m(cr[i], file, "cracks." + std::to_string(i));
      const Vec3 a = m.require_vec3("from"), b = m.require_vec3("to");
      if ((b - a).norm() == 0.0) m.fail("to", "the crack has zero length");
      model.options.cracks.push_back({a, b});
      m.finish();
    }
  }
  for (const char* section : {"loads", "constraints"}) {
    YAML::Node list = root.raw(section);
    if (!list || list.IsNull()) continue;
    if (!list.IsSequence()) root.fail(section, "expected a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      YamlMap item(list[i], file, std::string(section) + "." + std::to_string(i));
      if (std::string(section) == "loads")
        r.read_load(item);
      else
        r.read_constraint(item);
    }
  }
  const YAML::Node iv = root.raw("initial_velocity");
  if (iv && !iv.IsNull()) {
    if (!iv.IsSequence()) root.fail("initial_velocity", "expected a list of {set|at|box, velocity, angular}");
    for (std::size_t i = 0; i < iv.size(); ++i) {
      YamlMap m(iv[i], file, "initial_velocity." + std::to_string(i));
      VelocitySpec v;
      v.where = m.here();
      v.velocity = m.get_vec3("velocity", Vec3::Zero());  // [m/s]
      v.angular = m.get_vec3("angular", Vec3::Zero());    // [rad/s]
      if (!m.has("velocity") && !m.has("angular")) m.fail("velocity", "give velocity and/or angular");
      v.selection = r.read_selection(m, "all");
      m.finish();
      r.velocities.push_back(std::move(v));
    }
  }

  YamlMap solver = root.get_map("solver");
  read_solver_section(solver, {c.solver, c.quasi_static, c.explicit_dynamics});
  const SolverKindInfo& kind = solver_kind(c.solver.type);
  const Where* channel = nullptr;  // the first entry with its own history
  for (const LoadSpec& l : r.loads)
    if (l.has_history && !channel) channel = &l.where;
  for (const ConstraintSpec& cs : r.constraints)
    if (cs.has_history && !channel) channel = &cs.where;
  if (channel && !kind.load_channels)
    throw Error(channel->at("history"),
                "an entry's own history needs solver.type: quasi_static (other solvers scale "
                "every load by solver.history, or solve once)");
  solver.finish();
  if (timed_temperature && !kind.dynamic)
    root.fail("temperature", "a temperature history needs the explicit solver (solver.type: "
                             "explicit); static solvers take a constant field");
  c.timed_temperature = timed_temperature;
  if (YAML::Node ct = root.raw("contact"); ct && !ct.IsNull()) {
    if (!kind.dynamic)
      root.fail("contact", "only the explicit solver (solver.type: explicit) uses contact");
    if (!ct.IsSequence()) root.fail("contact", "expected a list of {type: plane, point, normal}");
    for (std::size_t i = 0; i < ct.size(); ++i) {
      YamlMap m(ct[i], file, "contact." + std::to_string(i));
      ContactPlane pl;
      pl.read(m);
      c.explicit_dynamics.contact.push_back(pl);
    }
  }
  c.has_initial_velocity = iv && !iv.IsNull();
  if (c.has_initial_velocity && !kind.dynamic)
    root.fail("initial_velocity", "only the explicit solver (solver.type: explicit) uses it");

  YamlMap out = root.get_map("output");
  c.output.read(out);
  if (YAML::Node pr = out.raw("probes"); pr && !pr.IsNull()) {
    if (!pr.IsSequence()) out.fail("probes", "expected a list of {name, at|set|box|where}");
    for (std::size_t i = 0; i < pr.size(); ++i) {
      YamlMap m(pr[i], file, "output.probes." + std::to_string(i));
      ProbeSpec probe;
      probe.where = m.here();
      probe.name = m.require_string("name");
      if (probe.name.empty() || probe.name.find_first_of(",\"\n") != std::string::npos)
        m.fail("name", "must be a non-empty name without commas or quotes (a CSV column prefix)");
      for (const auto& q : c.probes)
        if (q.name == probe.name) m.fail("name", "duplicate probe name '" + probe.name + "'");
      probe.selection = r.read_selection(m, "");
      m.finish();
      c.probes.push_back(std::move(probe));
    }
  }
  out.finish();
  if (c.output.dir.empty()) c.output.dir = std::filesystem::path("out") / c.name;

  root.finish();
  c.model = model;
  c.want_ids = r.want_ids;
  c.parts = std::move(r.plans);
  c.regions = std::move(r.regions);
  c.loads = std::move(r.loads);
  c.constraints = std::move(r.constraints);
  c.velocities = std::move(r.velocities);
  return c;
}

}  // namespace

namespace {

// yaml-cpp accepts a quoted string whose closing quote is missing: it runs on over the following
// lines. No value of a case spans lines inside quotes, so such a string is a missing quote.
void check_quoted_scalars(const YAML::Node& n, const std::string& text, const std::string& file) {
  if (n.IsScalar()) {
    const auto m = n.Mark();
    if (m.pos < 0 || std::size_t(m.pos) >= text.size()) return;
    const char q = text[m.pos];
    if (q != '"' && q != '\'') return;
    bool closed = false;
    for (std::size_t i = m.pos + 1; i < text.size() && text[i] != '\n'; ++i) {
      if (q == '"' && text[i] == '\\') {
        ++i;  // an escaped character
      } else if (text[i] == q) {
        if (q == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
          ++i;  // '' is a quote inside single quotes
        } else {
          closed = true;
          break;
        }
      }
    }
    if (!closed)
      throw Error(file + ":" + std::to_string(m.line + 1),
                  std::string("malformed YAML: the string quoted with ") + text[m.pos] +
                      " here runs on over several lines: is its closing quote missing?");
  } else if (n.IsMap()) {
    for (const auto& kv : n) check_quoted_scalars(kv.second, text, file);
  } else if (n.IsSequence()) {
    for (const auto& e : n) check_quoted_scalars(e, text, file);
  }
}

}  // namespace

CaseSpec read_case_spec_text(const std::string& text, const std::string& file,
                             const std::vector<std::string>& overrides) {
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    // A tab in the indentation is the most common cause, and yaml-cpp does not say so.
    std::string hint;
    std::istringstream lines(text);
    std::string line;
    for (int k = 0; std::getline(lines, line) && k <= e.mark.line; ++k) {
      const auto lead = line.find_first_not_of(" \t");
      if (line.substr(0, lead).find('\t') != std::string::npos) {
        hint = " (line " + std::to_string(k + 1) + " is indented with a tab: YAML indents with "
               "spaces only)";
        break;
      }
    }
    throw Error(file + ":" + std::to_string(e.mark.line + 1), "malformed YAML: " + e.msg + hint);
  }
  check_unique_keys(doc, file);
  check_quoted_scalars(doc, text, file);
  return read_spec(doc, file, std::filesystem::path(file), overrides);
}

CaseSpec read_case_spec(const std::filesystem::path& file,
                        const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw Error(file.string(), "is a directory, not a case file");
  std::ifstream in(file);
  if (!in) throw Error(file.string(), "cannot open the case file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error(file.string(), "the case file is empty");
  if (text.find('\0') != std::string::npos)
    throw Error(file.string(), "not a text file (it holds NUL bytes): give a YAML case file");
  return read_case_spec_text(text, file.string(), overrides);
}

}  // namespace pdshell
