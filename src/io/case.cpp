#include "io/case.hpp"

#include <muParser.h>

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
#include "geometry/shapes.hpp"
#include "io/gmsh_reader.hpp"
#include "geometry/surface.hpp"
#include "points/joints.hpp"
#include "core/limits.hpp"
#include "core/random.hpp"
#include "core/yaml_map.hpp"

namespace pdshell {
namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
  return s;
}

// ks_default: 1 with the corrected formulation, the seed's 5/6 with `formulation: seed`.
Material read_material(YamlMap m, const std::string& name, double ks_default) {
  Material mat;
  mat.name = name;
  mat.E = m.require_double("E");
  if (!(mat.E > 0.0)) m.fail("E", "Young's modulus must be positive");
  mat.nu = m.require_double("nu");
  if (!(mat.nu < 0.5) || !(mat.nu > -1.0))
    m.fail("nu", "Poisson's ratio must satisfy -1 < nu < 0.5");
  mat.alpha = m.get_double("alpha", 0.0);
  mat.rho = m.get_double("rho", 0.0);
  if (mat.rho < 0.0) m.fail("rho", "density must not be negative");
  mat.ks = m.get_double("ks", ks_default);
  if (!(mat.ks > 0.0)) m.fail("ks", "shear correction factor must be positive");
  mat.Gc = m.get_double("Gc", 0.0);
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
  Case& c;
  std::string file;
  std::map<std::string, Index> material_ids;
  double default_m = kDefaultHorizonFactor;

  Index material_of(YamlMap& part) {
    YAML::Node mn = part.raw("material");
    if (mn && mn.IsMap()) {
      c.cloud.materials.push_back(
          read_material(YamlMap(mn, file, part.path() + ".material"), part.path() + ".material",
                        ks_default()));
      return static_cast<Index>(c.cloud.materials.size() - 1);
    }
    if (mn && mn.IsScalar()) {
      auto it = material_ids.find(mn.Scalar());
      if (it == material_ids.end()) {
        std::vector<std::string> names;
        for (auto& [k, v] : material_ids) names.push_back(k);
        part.fail("material", "no material named '" + mn.Scalar() + "' (known: " + join(names) + ")");
      }
      return it->second;
    }
    if (material_ids.count("default")) return material_ids["default"];
    part.fail("material", "missing material: give one here, or a top-level 'material:' section");
  }

  std::vector<std::pair<Index, std::vector<int>>> layer_dofs;  // fictitious point -> fixed DOFs
  std::filesystem::path base_dir;  // relative file names in the case are relative to its folder
  std::vector<std::pair<std::string, std::string>> support_sets;  // (support name, its set)

  // Mesh parts, for selections by node or element id: the file's tags -> points. The maps are
  // made (a second read of the file) only when the case selects by id (`want_ids`).
  struct MeshIds {
    std::string file;                // as the case gives it, for messages
    bool per_node = false;           // points: nodes
    std::vector<Index> parts;        // the parts made of the mesh
    std::unordered_map<long long, Index> points;
  };
  std::vector<MeshIds> meshes;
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

  // A map (s, t) -> position from three muParser expressions (x, y, z) of named variables.
  static std::function<Vec3(double, double)> expression_map(YamlMap& g,
                                                            const std::array<std::string, 3>& keys,
                                                            const std::string& vs,
                                                            const std::string& vt) {
    struct Exprs {
      double s = 0, t = 0;
      mu::Parser p[3];
    };
    auto ex = std::make_shared<Exprs>();
    for (int c = 0; c < 3; ++c) {
      const std::string e = g.require_string(keys[c]);
      try {
        ex->p[c].DefineVar(vs, &ex->s);
        ex->p[c].DefineVar(vt, &ex->t);
        ex->p[c].DefineConst("pi", 3.14159265358979323846);
        ex->p[c].SetExpr(e);
        ex->p[c].Eval();
      } catch (const mu::Parser::exception_type& err) {
        g.fail(keys[c], "cannot evaluate '" + e + "': " + err.GetMsg());
      }
    }
    return [ex](double s, double t) {
      ex->s = s;
      ex->t = t;
      return Vec3(ex->p[0].Eval(), ex->p[1].Eval(), ex->p[2].Eval());
    };
  }

  // A thickness: a number (m) or a random one, {mean, distribution: uniform | normal,
  // spread | std, seed}: uniform in [mean − spread, mean + spread], or normal N(mean, std²)
  // truncated to mean ± 3 std (draws outside are redrawn); one draw per point, in point order,
  // from std::mt19937_64(seed) (core/random.hpp).
  struct Thickness {
    double mean = 0.0, spread = 0.0;
    bool random = false, normal = false;
    std::uint64_t seed = 1;
    std::mt19937_64 gen;
    double draw() {
      if (!random) return mean;
      if (!normal) return mean + spread * (2.0 * uniform01(gen) - 1.0);
      for (;;) {
        const double z = standard_normal(gen);
        if (std::abs(z) <= 3.0) return mean + spread * z;
      }
    }
  };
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
    const Index first_point = c.cloud.n_points();
    std::vector<std::string> id_groups;  // the parts' groups, for gmsh_tag_points

    std::vector<Index> added;
    std::vector<double> spacing_of;  // per added part: horizon_spacing override (0: automatic)
    GmshMesh mesh;  // read just before the points are built from it (io/gmsh_reader.hpp)
    if (points == "elements") {
      if (g.has("parts"))
        g.fail("parts", "a mesh of several parts needs 'points: nodes' (parts join at nodes)");
      g.finish();
      GmshPartSpec ms;
      ms.name = sp.name;
      ms.thickness = sp.thickness;
      ms.material = sp.material;
      ms.horizon_factor = sp.horizon_factor;
      ms.file = f;
      ms.scale = scale;
      ms.orientation_point = orientation;
      ms.fictitious_groups = clamped;
      for (const auto& G : clamped) support_sets.push_back({sp.name + "." + G, sp.name + "." + G});
      try {
        mesh = read_gmsh(f);
        added.push_back(add_gmsh_part(c.cloud, mesh, ms));
      } catch (const Error& e) {
        throw Error(g.where("file") + " (" + e.where() + ")", e.reason());
      }
      spacing_of.push_back(hs_all);
    } else {
      GmshNodeMeshSpec ns;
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
          for (const auto& p : c.cloud.parts)
            if (p.name == ps.name) m.fail("name", "duplicate part name '" + ps.name + "'");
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
      } else {
        spacing_of.push_back(hs_all);
      }
      g.finish();
      try {
        mesh = read_gmsh(f);
        added = add_gmsh_nodes(c.cloud, mesh, ns);
      } catch (const Error& e) {
        throw Error(g.where("file") + " (" + e.where() + ")", e.reason());
      }
    }
    MeshIds ids{g.get_string("file", ""), points == "nodes", added, {}};
    if (want_ids) {
      try {
        ids.points = gmsh_tag_points(mesh, ids.per_node, id_groups, c.cloud, first_point,
                                     c.cloud.n_points(), scale, f.string());
      } catch (const Error& e) {
        throw Error(g.where("file") + " (" + e.where() + ")", e.reason());
      }
    }
    meshes.push_back(std::move(ids));
    std::vector<char> fixed(c.cloud.n_points(), 0);
    for (Index k : added)
      for (Index p : c.cloud.sets[c.cloud.parts[k].name + ".fictitious"])
        if (!fixed[p]) {
          fixed[p] = 1;
          layer_dofs.push_back({p, {0, 1, 2, 3, 4, 5}});
        }
    for (std::size_t i = 0; i < added.size(); ++i)
      if (spacing_of[i] > 0.0) c.cloud.parts[added[i]].spacing = spacing_of[i];
    if (points == "nodes" && !clamped.empty())
      for (Index k : added)
        support_sets.push_back({c.cloud.parts[k].name + ".clamped",
                                c.cloud.parts[k].name + ".fictitious"});
    for (const std::string& group : clamped)
      for (Index k : added) warn_narrow_clamp(g, group, k);
    part.finish();
  }

  // A clamped group narrower than the horizon leaves the families of the material points next
  // to it reaching past the clamp (a softer support than intended): a warning. The group's width
  // is how far its fictitious points of part k lie from the part's nearest material point (N
  // rows of elements of side h: N h, with points per element or per node).
  void warn_narrow_clamp(YamlMap& g, const std::string& group, Index k) {
    const Part& part = c.cloud.parts[k];
    const auto fict = c.cloud.sets.find(part.name + "." + group);
    const auto real = c.cloud.sets.find(part.name);
    if (fict == c.cloud.sets.end() || real == c.cloud.sets.end() || real->second.empty()) return;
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
      grid.insert({key(cell(c.cloud.x[p], 0), cell(c.cloud.x[p], 1), cell(c.cloud.x[p], 2)), p});
    double width = 0.0;
    for (Index f : fict->second) {
      if (!c.cloud.fictitious[f]) continue;
      const Vec3& x = c.cloud.x[f];
      double d2 = std::numeric_limits<double>::infinity();
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj)
          for (int dl = -1; dl <= 1; ++dl) {
            const auto range =
                grid.equal_range(key(cell(x, 0) + di, cell(x, 1) + dj, cell(x, 2) + dl));
            for (auto it = range.first; it != range.second; ++it)
              d2 = std::min(d2, (c.cloud.x[it->second] - x).squaredNorm());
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
    c.warnings.push_back(
        g.where("clamped_groups") + ": the clamped group \"" + group + "\" of part \"" +
        part.name + "\" is " + num(width) + " m wide (its points lie at most that far from the " +
        "part's material points), narrower than the horizon delta = " + num(delta) +
        " m: the families next to it reach past the clamp, a softer support (clamp at least " +
        std::to_string(static_cast<int>(std::ceil(part.horizon_factor - 1e-9))) +
        " rows of elements, ceil(m))");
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
    for (const auto& p : c.cloud.parts)
      if (p.name == sp.name && !multi) part.fail("name", "duplicate part name '" + sp.name + "'");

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
      rs.profile = expression_map(g, {"r", "z", "r"}, "t", "unused");
      std::tie(rs.n_phi, rs.n_t) = counts(g, "n_phi", "n_t", 1.0, 1.0);
      rs.phi0 = ph.first, rs.phi1 = ph.second, rs.t0 = tr.first, rs.t1 = tr.second;
      rs.flip_normal = g.get_bool("flip_normal", false);
      revolution_surface(rs, sp);
    } else if (type == "parametric") {
      ParametricShape ms;
      const auto sr = range(g, "s", {0, 1}, true), tr = range(g, "t", {0, 1}, true);
      ms.r = expression_map(g, {"x", "y", "z"}, "s", "t");
      std::tie(ms.ns, ms.nt) = counts(g, "ns", "nt", 1.0, 1.0);
      ms.s0 = sr.first, ms.s1 = sr.second, ms.t0 = tr.first, ms.t1 = tr.second;
      ms.closed_s = g.get_bool("closed_s", false);
      ms.closed_t = g.get_bool("closed_t", false);
      ms.flip_normal = g.get_bool("flip_normal", false);
      parametric_surface(ms, sp);
    } else {
      g.fail("type", "unknown geometry type '" + type + "' (known: " + join(types) + ")");
    }
    g.finish();
    if (const double hs = part.get_double("horizon_spacing", 0.0); hs != 0.0) {
      if (!(hs > 0.0)) part.fail("horizon_spacing", "must be positive");
      sp.spacing = hs;
    }

    const std::vector<std::string> edges(sp.edge_names.begin(), sp.edge_names.end());
    auto check_edge = [&](const std::string& key, const std::string& e) {
      if (std::find(edges.begin(), edges.end(), e) == edges.end())
        part.fail(key, "no edge '" + e + "' (known: " + join(edges) + ")");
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
    for (const auto& es : sp.supports)
      support_sets.push_back({sp.name + "." + es.edge, sp.name + "." + es.edge + ".layers"});
    try {
      add_surface(c.cloud, sp, &layer_dofs, &c.cloud.ghosts);
    } catch (const Error& e) {
      throw Error(part.where("geometry"), e.reason());
    }
    if (thick.random) {  // the owners of the new part, in point order
      const Index id = static_cast<Index>(c.cloud.parts.size()) - 1;
      for (Index o = 0; o < c.cloud.n_owners(); ++o)
        if (c.cloud.owner_part[o] == id) c.cloud.owner_thickness[o] = thick.draw();
    }
    part.finish();
  }

  // A named set: exact name, or "<part>.<name>" when the structure has one part.
  const std::vector<Index>& find_set(YamlMap& m, const std::string& key, const std::string& name,
                                     bool edges_only) {
    std::string full = name;
    if (!c.cloud.sets.count(full) && c.cloud.parts.size() == 1)
      full = c.cloud.parts[0].name + "." + name;
    const bool ok = c.cloud.sets.count(full) && (!edges_only || c.cloud.edge_lengths.count(full));
    if (!ok) {
      std::vector<std::string> names;
      for (auto& [k, v] : c.cloud.sets)
        if (!edges_only || c.cloud.edge_lengths.count(k)) names.push_back(k);
      m.fail(key, std::string("no ") + (edges_only ? "edge" : "set") + " named '" + name +
                      "' (known: " + join(names) + ")");
    }
    return c.cloud.sets.at(full);
  }

  // The part a load entry is restricted to: its `part` key, or the part whose set it selects
  // (`set: panel` or `set: panel.<name>`); -1 for a selection across parts.
  Index part_index(const std::string& name) const {  // -1: no such part
    for (std::size_t i = 0; i < c.cloud.parts.size(); ++i)
      if (c.cloud.parts[i].name == name) return static_cast<Index>(i);
    return -1;
  }
  // The `part` key of an entry (-1 when absent), refused when it names no part.
  Index part_key(YamlMap& m) const {
    if (!m.has("part")) return -1;
    const std::string name = m.require_string("part");
    const Index k = part_index(name);
    if (k < 0) m.fail("part", "no part named '" + name + "'");
    return k;
  }

  Index part_of_selection(YamlMap& m) {
    if (m.has("part")) return part_key(m);
    if (!m.has("set")) return -1;
    const std::string set = resolved_set_name(m.require_string("set"));
    if (const Index k = part_index(set); k >= 0) return k;
    const auto dot = set.find('.');
    return dot == std::string::npos ? Index{-1} : part_index(set.substr(0, dot));
  }

  std::string resolved_set_name(const std::string& name) {
    if (!c.cloud.sets.count(name) && c.cloud.parts.size() == 1)
      return c.cloud.parts[0].name + "." + name;
    return name;
  }

  // The muParser expression m[key] of x, y, z (m) and pi, evaluated at the points `pts`.
  std::vector<double> point_expression(YamlMap& m, const std::string& key,
                                       const std::vector<Index>& pts) {
    const std::string expr = m.require_string(key);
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
        const Vec3& p = c.cloud.x[pts[i]];
        x = p[0], y = p[1], z = p[2];
        out[i] = parser.Eval();
      }
    } catch (const mu::Parser::exception_type& e) {
      m.fail(key, "cannot evaluate '" + expr + "': " + e.GetMsg());
    }
    return out;
  }

  // Points selected by the ids of a mesh part's nodes (`points: nodes`) or elements (`points:
  // elements`): `key` is "nodes" or "elements"; `part` names the part when there are several
  // meshes (and, for a mesh of several parts, restricts the nodes to that part's).
  std::vector<Index> select_ids(YamlMap& m, const std::string& key) {
    const bool nodes = key == "nodes";
    const char* what = nodes ? "node" : "element";
    const Index part = part_key(m);
    const MeshIds* mesh = nullptr;
    for (const MeshIds& r : meshes)
      if (part < 0 ? meshes.size() == 1
                   : std::find(r.parts.begin(), r.parts.end(), part) != r.parts.end())
        mesh = &r;
    if (!mesh)
      m.fail(part < 0 ? key : "part",
             meshes.empty() ? std::string("selects mesh ") + what +
                                  " ids, but no part is a mesh (geometry: {type: mesh})"
             : part < 0     ? "the structure has several meshes: name the part (part: ...)"
                            : "part '" + c.cloud.parts[part].name + "' is not made of a mesh");
    if (mesh->per_node != nodes)
      m.fail(key, "the mesh " + mesh->file + " has one point per " +
                      (nodes ? "element (points: elements): select by elements"
                             : "node (points: nodes): select by nodes"));
    const YAML::Node list = m.raw(key);
    std::vector<YAML::Node> items;
    if (list.IsScalar()) items.push_back(list);
    if (list.IsSequence())
      for (const auto& n : list) items.push_back(n);
    if (items.empty())
      m.fail(key, std::string("expected a list of ") + what + " ids (the mesh file's tags)");
    std::vector<Index> out;
    for (const YAML::Node& n : items) {
      long long id = 0;
      if (!n.IsScalar() || !YAML::convert<long long>::decode(n, id))
        m.fail(key, std::string("expected integer ") + what + " ids, found '" +
                        (n.IsScalar() ? n.Scalar() : std::string("a list or map")) + "'");
      const auto it = mesh->points.find(id);
      if (it == mesh->points.end())
        m.fail(key, std::string("no ") + what + " " + std::to_string(id) + " in the mesh " +
                        mesh->file + (nodes ? " (or a node of no element of the parts)" : ""));
      const Index p = it->second;
      if (part >= 0 && nodes) {
        bool in = false;
        for (Index o = c.cloud.owner_offset[p]; o < c.cloud.owner_offset[p + 1]; ++o)
          in = in || c.cloud.owner_part[o] == part;
        if (!in)
          m.fail(key, "node " + std::to_string(id) + " is not in part '" +
                          c.cloud.parts[part].name + "'");
      }
      if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
    }
    return out;
  }

  // Points selected by `set`, `at` (nearest real point), `box` ([min, max] corners), `where`
  // (a muParser expression of x, y, z, non-zero where selected), or mesh `nodes` / `elements`.
  std::vector<Index> select(YamlMap& m, const std::string& default_set) {
    const int given = m.has("set") + m.has("at") + m.has("box") + m.has("where") +
                      m.has("nodes") + m.has("elements");
    if (given > 1) m.fail("", "give only one of set, at, box, where, nodes, elements");
    for (const char* key : {"nodes", "elements"})
      if (m.has(key)) return select_ids(m, key);
    if (m.has("where")) {
      std::vector<Index> all(c.cloud.n_points()), out;
      for (Index p = 0; p < c.cloud.n_points(); ++p) all[p] = p;
      const std::vector<double> v = point_expression(m, "where", all);
      for (Index p = 0; p < c.cloud.n_points(); ++p)
        if (v[p] != 0.0) out.push_back(p);
      if (out.empty()) m.fail("where", "'" + m.require_string("where") + "' selects no points");
      return out;
    }
    if (m.has("at")) {
      const Vec3 at = m.require_vec3("at");
      Index best = -1;
      double bd = std::numeric_limits<double>::max();
      for (Index p = 0; p < c.cloud.n_points(); ++p) {
        if (c.cloud.fictitious[p]) continue;
        const double d = (c.cloud.x[p] - at).squaredNorm();
        if (d < bd) bd = d, best = p;
      }
      if (best < 0) m.fail("at", "the model has no material points");
      return {best};
    }
    if (m.has("box")) {
      YAML::Node b = m.raw("box");
      if (!b.IsSequence() || b.size() != 2 || !b[0].IsSequence() || b[0].size() != 3 ||
          !b[1].IsSequence() || b[1].size() != 3)
        m.fail("box", "expected [[xmin, ymin, zmin], [xmax, ymax, zmax]]");
      Vec3 lo, hi;
      for (int i = 0; i < 3; ++i) {
        lo[i] = YamlMap::to_double(b[0][i], m.where("box"));
        hi[i] = YamlMap::to_double(b[1][i], m.where("box"));
      }
      std::vector<Index> out;
      for (Index p = 0; p < c.cloud.n_points(); ++p) {
        const Vec3& x = c.cloud.x[p];
        if ((x.array() >= lo.array()).all() && (x.array() <= hi.array()).all()) out.push_back(p);
      }
      if (out.empty()) m.fail("box", "selects no points");
      return out;
    }
    const std::string name = m.get_string("set", default_set);
    if (name.empty()) m.fail("set", "missing: give set, at or box");
    const auto& s = find_set(m, "set", name, false);
    if (s.empty()) m.fail("set", "set '" + name + "' is empty");
    return s;
  }

  // Where read_load adds its forces: c.f_ext, or the channel of an entry with a `history`.
  std::vector<double>* force_target = nullptr;

  void add_force(Index p, const Vec3& f, const Vec3& mom) {
    std::vector<double>& t = force_target ? *force_target : c.f_ext;
    for (int a = 0; a < 3; ++a) {
      t[kDofsPerPoint * p + a] += f[a];
      t[kDofsPerPoint * p + 3 + a] += mom[a];
    }
  }

  // An entry's own `history` (quasi-static runs): a channel with its own load factor.
  LoadChannel* open_channel(YamlMap& m) {
    if (!m.has("history")) return nullptr;
    LoadChannel ch;
    ch.where = m.where("history");
    read_history(m, ch.history);
    ch.f_ext.assign(c.f_ext.size(), 0.0);
    ch.prescribed.assign(c.f_ext.size(), 0.0);
    c.channels.push_back(std::move(ch));
    return &c.channels.back();
  }

  // Seed §7.7, Eq. 63–67: the pressure of a fluid that fills a closed shell and decelerates
  // with it. Fluid acceleration a (m/s², e.g. upward when a falling egg is stopped), up = a/|a|.
  // A selected point k whose outward normal n_k faces away from a (c_k = n_k·up < 0) carries
  // the fluid column between it and the shell's opposite side along up, of height H_k:
  //   F_z = ρ V_k |a| with V_k = (A_k |c_k|) H_k (the column over the projection of A_k),
  //   F_n = F_z / |c_k| along n_k, p_k = F_n / A_k = ρ |a| H_k.
  // H_k: the selected point j on the far side (c_j > 0) nearest to the line x_k + s·up (s > 0),
  // refined to where that line meets j's tangent plane. Other points get nothing.
  void read_fluid_inertia(YamlMap& m) {
    const double rho = m.require_double("density");  // [kg/m³]
    if (!(rho > 0.0)) m.fail("density", "fluid density must be positive (kg/m^3)");
    const Vec3 a = m.require_vec3("acceleration");     // [m/s²]
    if (!(a.norm() > 0.0)) m.fail("acceleration", "must not be zero (m/s^2)");
    const Vec3 up = a.normalized();
    const std::vector<Index> pts = select(m, "all");
    std::vector<Vec3> normal(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      Vec3 nsum = Vec3::Zero();
      for (Index o = c.cloud.owner_offset[pts[i]]; o < c.cloud.owner_offset[pts[i] + 1]; ++o)
        nsum += c.cloud.owner_area[o] * c.cloud.owner_normal[o];
      normal[i] = nsum.normalized();
    }
    std::vector<Index> far;  // far-side points, in selection order
    std::vector<Vec3> far_n;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (normal[i].dot(up) > 0.0) far.push_back(pts[i]), far_n.push_back(normal[i]);
    // The far points on a grid in the plane normal to up: a loaded point's nearest line
    // neighbour is searched ring by ring around its cell (not over all far points).
    const Vec3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
    auto plane = [&](const Vec3& x) { return std::array<double, 2>{x.dot(e1), x.dot(e2)}; };
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (Index p : far) {
      const auto u = plane(c.cloud.x[p]);
      for (int d = 0; d < 2; ++d) lo[d] = std::min(lo[d], u[d]), hi[d] = std::max(hi[d], u[d]);
    }
    const double extent = far.empty() ? 0.0 : std::max(hi[0] - lo[0], hi[1] - lo[1]);
    const double cell = extent > 0.0 ? extent / std::max(1.0, std::sqrt(double(far.size()))) : 1.0;
    const std::string closed_msg =
        "no selected point lies beyond a loaded point along the acceleration: fluid_inertia "
        "needs a closed surface with outward normals";
    if (far.empty()) {  // an open surface (a bowl opening along up), or inward normals
      bool any_loaded = false;
      for (const Vec3& nk : normal) any_loaded = any_loaded || nk.dot(up) < 0.0;
      m.fail("acceleration", any_loaded ? closed_msg
                                        : "no selected point has its outward normal against "
                                          "the acceleration (is the normal outward?)");
    }
    auto cell_of = [&](const std::array<double, 2>& u) {  // clamped: a far-off point stays in range
      auto idx = [&](int d) {
        return std::int64_t(std::clamp(std::floor((u[d] - lo[d]) / cell), -1e15, 1e15));
      };
      return std::array<std::int64_t, 2>{idx(0), idx(1)};
    };
    const std::int64_t n_cells = far.empty() ? 0 : cell_of({hi[0], hi[1]})[0] + 1;
    const std::int64_t n_cells_y = far.empty() ? 0 : cell_of({hi[0], hi[1]})[1] + 1;
    std::vector<std::vector<std::uint32_t>> grid(n_cells * n_cells_y);
    for (std::size_t i = 0; i < far.size(); ++i) {
      const auto g = cell_of(plane(c.cloud.x[far[i]]));
      grid[g[0] * n_cells_y + g[1]].push_back(static_cast<std::uint32_t>(i));
    }
    std::size_t n_loaded = 0;
    for (std::size_t ik = 0; ik < pts.size(); ++ik) {
      const Index k = pts[ik];
      const Vec3& nk = normal[ik];
      const double ck = nk.dot(up);
      if (!(ck < 0.0)) continue;
      const Vec3& xk = c.cloud.x[k];
      // Nearest to the line x_k + s·up (s > 0); ties to the first in selection order.
      double best = std::numeric_limits<double>::max();
      std::size_t best_i = far.size();
      const auto gk = cell_of(plane(xk));
      const std::int64_t r_max = std::max(n_cells, n_cells_y) + std::abs(gk[0]) + std::abs(gk[1]);
      for (std::int64_t r = 0; r <= r_max; ++r) {
        for (std::int64_t gx = gk[0] - r; gx <= gk[0] + r; ++gx)
          for (std::int64_t gy = gk[1] - r; gy <= gk[1] + r; ++gy) {
            if (std::max(std::abs(gx - gk[0]), std::abs(gy - gk[1])) != r) continue;  // ring
            if (gx < 0 || gy < 0 || gx >= n_cells || gy >= n_cells_y) continue;
            for (std::uint32_t i : grid[gx * n_cells_y + gy]) {
              const Vec3 d = c.cloud.x[far[i]] - xk;
              const double s_along = d.dot(up);
              if (!(s_along > 0.0)) continue;
              const double perp = (d - s_along * up).squaredNorm();
              if (perp < best || (perp == best && i < best_i)) best = perp, best_i = i;
            }
          }
        // Points of later rings lie at least r cells away in the plane.
        const double reach = r * cell;
        if (best_i < far.size() && best < reach * reach * (1.0 - 1e-12)) break;
      }
      double H = -1.0;
      if (best_i < far.size()) {
        const Vec3 d = c.cloud.x[far[best_i]] - xk;
        const double s_along = d.dot(up);
        const double cn = far_n[best_i].dot(up);
        H = cn > 0.2 ? far_n[best_i].dot(d) / cn : s_along;  // tangent-plane intersection
        if (!(H > 0.0)) H = s_along;
      }
      if (H < 0.0) m.fail("acceleration", closed_msg);
      const double p = rho * a.norm() * H;  // [Pa]
      for (Index o = c.cloud.owner_offset[k]; o < c.cloud.owner_offset[k + 1]; ++o)
        add_force(k, p * c.cloud.owner_area[o] * c.cloud.owner_normal[o], Vec3::Zero());
      ++n_loaded;
    }
    if (n_loaded == 0)
      m.fail("acceleration", "no selected point has its outward normal against the "
                             "acceleration (is the normal outward?)");
  }

  void read_load(YamlMap m) {
    static const std::vector<std::string> types = {"edge_load", "pressure", "point_force",
                                                   "body_force", "gravity", "fluid_inertia"};
    const std::string type = m.require_string("type");
    LoadChannel* ch = open_channel(m);
    force_target = ch ? &ch->f_ext : nullptr;
    if (type == "edge_load") {
      const std::string edge = m.require_string("edge");
      const auto& pts = find_set(m, "edge", edge, true);
      const std::string name = resolved_set_name(edge);
      const auto& len = c.cloud.edge_lengths.at(name);
      const Vec3 p = m.require_vec3("force_per_length");
      // Where the line load acts: on the edge line (the corrected formulation's default: a point
      // of an edge row lies half a cell inside, so it also gets the moment of the load about it,
      // its bending part — the drilling part is left out) or on the edge row's points (the seed).
      const std::string at = m.get_string("acts_at", seed ? "row" : "edge");
      if (at != "edge" && at != "row")
        m.fail("acts_at", "must be 'edge' (the line load acts on the edge line) or 'row' (on the "
                          "edge row's points), not '" + at + "'");
      const auto off = c.cloud.edge_offsets.find(name);
      // The in-plane part on a flat part's generated edge (`in_plane: consistent`, the corrected
      // formulation's default): distributed as the boundary forces of the uniform membrane state
      // it induces, once the model is built (solver/edge_loads.hpp); `row`: on the edge row.
      const std::string in_plane = m.get_string("in_plane", seed ? "row" : "consistent");
      if (in_plane != "consistent" && in_plane != "row")
        m.fail("in_plane", "must be 'consistent' (the boundary forces of the uniform membrane "
                           "state) or 'row' (on the edge row's points), not '" + in_plane + "'");
      const Index part = pts.empty() ? -1 : c.cloud.owner_part[c.cloud.owner_offset[pts[0]]];
      bool flat = in_plane == "consistent" && off != c.cloud.edge_offsets.end() && part >= 0;
      Vec3 nz = Vec3::Zero();
      for (Index o = 0; flat && o < c.cloud.n_owners(); ++o) {
        if (c.cloud.owner_part[o] != part) continue;
        if (nz == Vec3::Zero()) nz = c.cloud.owner_normal[o];
        flat = (c.cloud.owner_normal[o] - nz).norm() <= 1e-12;
      }
      // The edge's outward normal from its first point's offset to the edge line (a row on the
      // edge itself has none: then the row carries the load).
      const Vec3 off0 = flat && !off->second.empty() ? off->second[0] : Vec3::Zero();
      const Vec3 n_edge = off0 - off0.dot(nz) * nz;
      flat = flat && n_edge.norm() > 0.0;
      Vec3 p_in = Vec3::Zero();
      if (flat) {
        p_in = p - p.dot(nz) * nz;
        MembraneEdgeLoad ml;
        ml.edge = pts;
        ml.part = part;
        ml.load = p_in;
        ml.normal = n_edge.normalized();
        for (double l : len) ml.length += l;
        ml.channel = ch ? static_cast<int>(c.channels.size()) - 1 : -1;
        if (p_in.norm() > 0.0) c.membrane_edge_loads.push_back(std::move(ml));
      }
      const Vec3 pr = flat ? Vec3(p.dot(nz) * nz) : p;  // what the edge row carries
      for (std::size_t i = 0; i < pts.size(); ++i) {
        Vec3 mom = Vec3::Zero();
        if (at == "edge" && off != c.cloud.edge_offsets.end()) {
          const Index o = c.cloud.owner_offset[pts[i]];
          const Vec3& nrm = c.cloud.owner_normal[o];
          mom = off->second[i].cross(pr * len[i]);
          mom -= mom.dot(nrm) * nrm;
        }
        add_force(pts[i], pr * len[i], mom);
      }
    } else if (type == "pressure") {
      // A pressure acts on the surface of the part it is given for: at a joint point only that
      // part's owner is loaded (the other parts' owners there are other surfaces).
      const double value = m.require_double("value");
      const Index only = part_of_selection(m);
      for (Index p : select(m, "all"))
        for (Index o = c.cloud.owner_offset[p]; o < c.cloud.owner_offset[p + 1]; ++o)
          if (only < 0 || c.cloud.owner_part[o] == only)
            add_force(p, value * c.cloud.owner_area[o] * c.cloud.owner_normal[o], Vec3::Zero());
    } else if (type == "body_force") {
      const Vec3 b = m.require_vec3("value");
      for (Index p : select(m, "all"))
        for (Index o = c.cloud.owner_offset[p]; o < c.cloud.owner_offset[p + 1]; ++o)
          add_force(p, b * c.cloud.owner_area[o], Vec3::Zero());
    } else if (type == "gravity") {
      const Vec3 g = m.require_vec3("acceleration");  // [m/s²]: force ρ A h g per owner
      for (Index p : select(m, "all"))
        for (Index o = c.cloud.owner_offset[p]; o < c.cloud.owner_offset[p + 1]; ++o) {
          const double rho = c.cloud.materials[c.cloud.owner_material[o]].rho;
          if (!(rho > 0.0)) m.fail("acceleration", "gravity needs a positive material density rho");
          add_force(p, rho * c.cloud.owner_area[o] * c.cloud.owner_thickness[o] * g, Vec3::Zero());
        }
    } else if (type == "fluid_inertia") {
      read_fluid_inertia(m);
    } else if (type == "point_force") {
      const Vec3 f = m.get_vec3("force", Vec3::Zero());
      const Vec3 mom = m.get_vec3("moment", Vec3::Zero());
      if (!m.has("force") && !m.has("moment")) m.fail("force", "give force and/or moment");
      const auto pts = select(m, "");
      for (Index p : pts) add_force(p, f / pts.size(), mom / pts.size());
    } else {
      m.fail("type", "unknown load type '" + type + "' (known: " + join(types) + ")");
    }
    force_target = nullptr;
    m.finish();
  }

  void read_constraint(YamlMap m) {
    const std::vector<Index> pts = select(m, "");  // first: its keys are then known to fail()
    const int group = static_cast<int>(c.support_names.size());
    c.support_names.push_back(m.path());
    for (Index p : pts)
      if (c.support_of[p] < 0) c.support_of[p] = group;
    const std::vector<int> ids = parse_dofs(m, "dofs");
    const double value = m.get_double("value", 0.0);
    LoadChannel* ch = open_channel(m);
    for (Index p : pts)
      for (int id : ids) {
        const std::int64_t d = kDofsPerPoint * p + id;
        c.fixed[d] = 1;
        c.prescribed[d] = ch ? 0.0 : value;
        for (auto& other : c.channels) other.prescribed[d] = 0.0;  // the last entry wins
        if (ch) ch->prescribed[d] = value;
      }
    m.finish();
  }

  // A region overrides the thickness (or scales it) and/or the material of the owners of the
  // selected points, optionally only those of one part: grooves, notches, stiffer patches.
  void read_region(YamlMap m) {
    const std::vector<Index> pts = select(m, "");
    const bool has_h = m.has("thickness"), has_f = m.has("thickness_factor");
    if (has_h && has_f) m.fail("thickness_factor", "give thickness or thickness_factor, not both");
    Thickness h;
    if (has_h) h = read_thickness(m, "thickness");
    const double f = has_f ? m.require_double("thickness_factor") : 1.0;
    if (has_f && !(f > 0.0)) m.fail("thickness_factor", "must be positive");
    Index mat = -1;
    if (m.has("material")) {
      const std::string name = m.require_string("material");
      if (!material_ids.count(name)) m.fail("material", "no material named '" + name + "'");
      mat = material_ids.at(name);
    }
    const Index part = part_key(m);
    const bool no_fail = !m.get_bool("breakable", true);
    if (!has_h && !has_f && mat < 0 && !no_fail)
      m.fail("", "give thickness, thickness_factor, material or breakable: false");
    // breakable: false — a no-fail zone (around point loads and supports, where a lattice
    // concentrates strain): the owners get a copy of their material without Gc. A bond breaks
    // only if one of its ends can, so bonds inside the zone never break.
    auto no_fail_copy = [&](Index id) {
      const std::string name = c.cloud.materials[id].name + " (no fail)";
      for (std::size_t i = 0; i < c.cloud.materials.size(); ++i)
        if (c.cloud.materials[i].name == name) return static_cast<Index>(i);
      Material copy = c.cloud.materials[id];
      copy.name = name;
      copy.Gc = 0.0;
      c.cloud.materials.push_back(copy);
      return static_cast<Index>(c.cloud.materials.size() - 1);
    };
    for (Index p : pts) {
      const double hp = has_h ? h.draw() : 0.0;  // one draw per selected point
      for (Index o = c.cloud.owner_offset[p]; o < c.cloud.owner_offset[p + 1]; ++o) {
        if (part >= 0 && c.cloud.owner_part[o] != part) continue;
        if (has_h) c.cloud.owner_thickness[o] = hp;
        c.cloud.owner_thickness[o] *= f;
        if (mat >= 0) c.cloud.owner_material[o] = mat;
        if (no_fail) c.cloud.owner_material[o] = no_fail_copy(c.cloud.owner_material[o]);
      }
    }
    m.finish();
  }

  // `temperature`: a number (K), one entry {value | expression, selection, history,
  // interpolation} or a list of them; the entries add up. Returns the entries with their
  // per-point ΔT (0 outside their selection); `timed` is set when one has a history.
  std::vector<TemperatureLoad> read_temperature(YAML::Node n, YamlMap& root, bool& timed) {
    std::vector<TemperatureLoad> loads;
    timed = false;
    if (!n || n.IsNull()) return loads;
    const Index np = c.cloud.n_points();
    if (n.IsScalar()) {
      loads.push_back({std::vector<double>(np, YamlMap::to_double(n, root.where("temperature"))),
                       {}, false});
      return loads;
    }
    auto entry = [&](YamlMap m) {
      TemperatureLoad l;
      l.dT.assign(np, 0.0);
      if (m.has("value") == m.has("expression"))
        m.fail("", "give exactly one of value (K) or expression (of x, y, z in m)");
      const bool selected = m.has("set") || m.has("at") || m.has("box") || m.has("where") ||
                            m.has("nodes") || m.has("elements");
      std::vector<Index> pts;
      if (selected) {
        pts = select(m, "");
      } else {
        pts.resize(np);
        for (Index p = 0; p < np; ++p) pts[p] = p;  // fictitious points too: their bonds see T
      }
      if (m.has("value")) {
        const double v = m.require_double("value");
        for (Index p : pts) l.dT[p] = v;
      } else {
        const std::vector<double> v = point_expression(m, "expression", pts);
        for (std::size_t i = 0; i < pts.size(); ++i) {
          if (!std::isfinite(v[i])) m.fail("expression", "is not finite at a point");
          l.dT[pts[i]] = v[i];
        }
      }
      read_history(m, l.history);
      if (!l.history.empty()) timed = true;
      const std::string interp = m.get_string("interpolation", "linear");
      if (interp != "linear" && interp != "step")
        m.fail("interpolation", "unknown interpolation '" + interp + "' (known: linear, step)");
      if (m.has("interpolation") && l.history.empty())
        m.fail("interpolation", "needs a history");
      l.step = interp == "step";
      m.finish();
      loads.push_back(std::move(l));
    };
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i)
        entry(YamlMap(n[i], file, "temperature." + std::to_string(i)));
    } else {
      entry(YamlMap(n, file, "temperature"));
    }
    return loads;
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

Case build_case(YAML::Node doc, const std::string& file, const std::filesystem::path& path,
                const std::vector<std::string>& overrides) {
  if (!doc || !doc.IsMap()) throw Error(file, "expected a YAML map of sections at the top level");
  for (const auto& o : overrides) apply_override(doc, o, file);
  Case c;
  c.file = path;
  Reader r{c, file, {}, kDefaultHorizonFactor, {}, path.has_parent_path() ? path.parent_path() : ".", {}, {},
           false};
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
  c.model = model.options;
  r.default_m = model.horizon_factor;
  r.seed = model.seed();
  const double join_tol = model.join_tolerance;

  if (root.has("material")) {
    c.cloud.materials.push_back(read_material(root.require_map("material"), "default", r.ks_default()));
    r.material_ids["default"] = 0;
  }
  if (root.has("materials")) {
    YamlMap mats = root.require_map("materials");
    for (const auto& kv : doc["materials"]) {
      const std::string name = kv.first.as<std::string>();
      c.cloud.materials.push_back(read_material(mats.require_map(name), name, r.ks_default()));
      r.material_ids[name] = static_cast<Index>(c.cloud.materials.size() - 1);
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
  if (c.cloud.parts.size() > 1) {
    double smin = c.cloud.parts[0].spacing;
    for (const auto& p : c.cloud.parts) smin = std::min(smin, p.spacing);
    std::vector<Index> joined;
    join_parts(c.cloud, join_tol * smin, &r.layer_dofs, &c.cloud.ghosts, &joined);
    for (auto& mesh : r.meshes)
      for (auto& [tag, p] : mesh.points) p = joined[p];
  }
  c.cloud.finalize();
  {  // The families' size before they are built: π m² bonds per point, at most the part's points.
    std::vector<double> n_part(c.cloud.parts.size(), 0.0);
    for (Index o = 0; o < c.cloud.n_owners(); ++o) n_part[c.cloud.owner_part[o]] += 1.0;
    std::int64_t nb = 0;
    for (std::size_t k = 0; k < n_part.size(); ++k)
      nb += estimate_bonds(n_part[k], c.cloud.parts[k].horizon_factor);
    check_memory(file + ": model", estimate_memory(c.cloud.n_points(), nb), SolverMemory::none, "");
  }
  auto& real = c.cloud.sets["all"];
  for (Index p = 0; p < c.cloud.n_points(); ++p)
    if (!c.cloud.fictitious[p]) real.push_back(p);

  const std::int64_t nd = std::int64_t{kDofsPerPoint} * c.cloud.n_points();
  c.f_ext.assign(nd, 0.0);
  c.fixed.assign(nd, 0);
  c.prescribed.assign(nd, 0.0);
  for (const auto& [p, dofs] : r.layer_dofs)
    for (int a : dofs) c.fixed[kDofsPerPoint * p + a] = 1;
  for (const auto& g : c.cloud.ghosts)  // dependent DOFs: not unknowns of the solvers
    for (int a = 0; a < kDofsPerPoint; ++a) c.fixed[kDofsPerPoint * g.point + a] = 1;
  c.support_of.assign(c.cloud.n_points(), -1);
  for (const auto& [name, set] : r.support_sets) {
    const auto it = c.cloud.sets.find(set);
    if (it == c.cloud.sets.end()) continue;
    const int group = static_cast<int>(c.support_names.size());
    c.support_names.push_back(name);
    for (Index p : it->second)
      if (c.support_of[p] < 0) c.support_of[p] = group;
  }

  if (YAML::Node rg = root.raw("regions"); rg && !rg.IsNull()) {
    if (!rg.IsSequence()) root.fail("regions", "expected a list of {set|at|box|where, thickness}");
    for (std::size_t i = 0; i < rg.size(); ++i)
      r.read_region(YamlMap(rg[i], file, "regions." + std::to_string(i)));
  }
  bool timed_temperature = false;
  std::vector<TemperatureLoad> temperatures =
      r.read_temperature(root.raw("temperature"), root, timed_temperature);
  apply_temperatures(temperatures, 0.0, c.cloud.temperature);
  if (YAML::Node cr = root.raw("cracks"); cr && !cr.IsNull()) {
    if (!cr.IsSequence()) root.fail("cracks", "expected a list of {from: [x, y, z], to: [x, y, z]}");
    for (std::size_t i = 0; i < cr.size(); ++i) {
      YamlMap m(cr[i], file, "cracks." + std::to_string(i));
      const Vec3 a = m.require_vec3("from"), b = m.require_vec3("to");
      if ((b - a).norm() == 0.0) m.fail("to", "the crack has zero length");
      c.model.cracks.push_back({a, b});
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

  if (YAML::Node iv = root.raw("initial_velocity"); iv && !iv.IsNull()) {
    if (!iv.IsSequence()) root.fail("initial_velocity", "expected a list of {set|at|box, velocity, angular}");
    c.initial_velocity.assign(nd, 0.0);
    for (std::size_t i = 0; i < iv.size(); ++i) {
      YamlMap m(iv[i], file, "initial_velocity." + std::to_string(i));
      const Vec3 v = m.get_vec3("velocity", Vec3::Zero());      // [m/s]
      const Vec3 w = m.get_vec3("angular", Vec3::Zero());       // [rad/s]
      if (!m.has("velocity") && !m.has("angular")) m.fail("velocity", "give velocity and/or angular");
      for (Index p : r.select(m, "all"))
        for (int a = 0; a < 3; ++a) {
          c.initial_velocity[kDofsPerPoint * p + a] = v[a];
          c.initial_velocity[kDofsPerPoint * p + 3 + a] = w[a];
        }
      m.finish();
    }
  }

  YamlMap solver = root.get_map("solver");
  read_solver_section(solver, {c.solver, c.quasi_static, c.explicit_dynamics});
  const SolverKindInfo& kind = solver_kind(c.solver.type);
  if (!c.channels.empty() && !kind.load_channels)
    throw Error(c.channels.front().where,
                "an entry's own history needs solver.type: quasi_static (other solvers scale "
                "every load by solver.history, or solve once)");
  solver.finish();
  if (timed_temperature) {
    if (!kind.dynamic)
      root.fail("temperature", "a temperature history needs the explicit solver (solver.type: "
                               "explicit); static solvers take a constant field");
    c.explicit_dynamics.temperature = temperatures;
  }
  if (YAML::Node ct = root.raw("contact"); ct && !ct.IsNull()) {
    if (!kind.dynamic)
      root.fail("contact", "only the explicit solver (solver.type: explicit) uses contact");
    if (!ct.IsSequence()) root.fail("contact", "expected a list of {type: plane, point, normal}");
    for (std::size_t i = 0; i < ct.size(); ++i) {
      YamlMap m(ct[i], file, "contact." + std::to_string(i));
      const std::string type = m.get_string("type", "plane");
      if (type != "plane") m.fail("type", "unknown contact type '" + type + "' (known: plane)");
      ContactPlane pl;
      pl.point = m.require_vec3("point");
      const Vec3 nrm = m.require_vec3("normal");
      if (!(nrm.norm() > 0.0)) m.fail("normal", "must not be zero");
      pl.normal = nrm.normalized();
      pl.stiffness = m.get_double("stiffness", 0.0);
      if (m.has("stiffness") && !(pl.stiffness > 0.0))
        m.fail("stiffness", "must be positive (N/m per point; leave it out for the automatic one)");
      pl.stiffness_factor = m.get_double("stiffness_factor", 0.01);
      if (m.has("stiffness_factor") && m.has("stiffness"))
        m.fail("stiffness_factor", "give stiffness or stiffness_factor, not both");
      if (!(pl.stiffness_factor > 0.0 && pl.stiffness_factor <= 1.0))
        m.fail("stiffness_factor", "must be in (0, 1]");
      m.finish();
      c.explicit_dynamics.contact.push_back(pl);
    }
  }
  if (!c.initial_velocity.empty() && !kind.dynamic)
    root.fail("initial_velocity", "only the explicit solver (solver.type: explicit) uses it");

  YamlMap out = root.get_map("output");
  c.output.read(out);
  if (YAML::Node pr = out.raw("probes"); pr && !pr.IsNull()) {
    if (!pr.IsSequence()) out.fail("probes", "expected a list of {name, at|set|box|where}");
    for (std::size_t i = 0; i < pr.size(); ++i) {
      YamlMap m(pr[i], file, "output.probes." + std::to_string(i));
      OutputSettings::Probe probe;
      probe.name = m.require_string("name");
      if (probe.name.empty() || probe.name.find_first_of(",\"\n") != std::string::npos)
        m.fail("name", "must be a non-empty name without commas or quotes (a CSV column prefix)");
      for (const auto& q : c.output.probes)
        if (q.name == probe.name) m.fail("name", "duplicate probe name '" + probe.name + "'");
      for (Index p : r.select(m, ""))
        if (!c.cloud.fictitious[p]) probe.points.push_back(p);
      if (probe.points.empty()) m.fail("", "the probe selects no material points");
      m.finish();
      c.output.probes.push_back(std::move(probe));
    }
  }
  out.finish();
  if (c.output.dir.empty()) c.output.dir = std::filesystem::path("out") / c.name;

  root.finish();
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

Case read_case_text(const std::string& text, const std::string& file,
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
  return build_case(doc, file, std::filesystem::path(file), overrides);
}

Case read_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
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
  return read_case_text(text, file.string(), overrides);
}

}  // namespace pdshell
