#include "geometry/gmsh.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <queue>
#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "core/error.hpp"

namespace pdshell {
namespace {

// Whitespace-separated tokens of the whole file, each with its line, so that every message can
// say where (Gmsh itself reads the format with fscanf, so line breaks carry no meaning).
class Reader {
 public:
  Reader(std::string text, std::string file) : text_(std::move(text)), file_(std::move(file)) {}

  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }

  std::string_view token(std::string_view what) {
    skip_space();
    tok_line_ = line_;
    if (pos_ >= text_.size()) fail("unexpected end of file (expected " + std::string(what) + ")");
    const std::size_t b = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return std::string_view(text_).substr(b, pos_ - b);
  }

  long long integer(std::string_view what) {
    const std::string_view t = token(what);
    long long v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size())
      fail("expected an integer (" + std::string(what) + "), found '" + std::string(t) + "'");
    return v;
  }

  int int32(std::string_view what) {
    const long long v = integer(what);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      fail(std::string(what) + " " + std::to_string(v) + " is out of range");
    return static_cast<int>(v);
  }

  // A count of items that follow: each needs at least one character, which bounds it.
  long long count(std::string_view what) {
    const long long v = integer(what);
    if (v < 0 || static_cast<std::size_t>(v) > text_.size() - pos_)
      fail("invalid " + std::string(what) + " " + std::to_string(v));
    return v;
  }

  double real(std::string_view what) {
    std::string_view t = token(what);
    const std::string_view full = t;
    if (t.size() > 1 && t[0] == '+') t.remove_prefix(1);  // from_chars rejects a leading '+'
    double v = 0.0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
      fail("expected a finite number (" + std::string(what) + "), found '" + std::string(full) +
           "'");
    return v;
  }

  std::string quoted(std::string_view what) {
    skip_space();
    tok_line_ = line_;
    if (pos_ >= text_.size() || text_[pos_] != '"') fail("expected a quoted " + std::string(what));
    const std::size_t e = text_.find('"', pos_ + 1);
    if (e == std::string::npos) fail("unterminated quoted " + std::string(what));
    std::string s = text_.substr(pos_ + 1, e - pos_ - 1);
    line_ += static_cast<int>(std::count(s.begin(), s.end(), '\n'));
    pos_ = e + 1;
    return s;
  }

  void expect(std::string_view want) {
    const std::string_view t = token(want);
    if (t != want) fail("expected " + std::string(want) + ", found '" + std::string(t) + "'");
  }

  int line() const { return tok_line_; }  // of the last token read

  [[noreturn]] void fail(const std::string& reason) const { fail_at(tok_line_, reason); }
  [[noreturn]] void fail_at(int line, const std::string& reason) const {
    throw Error(file_ + ":" + std::to_string(line), reason);
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string text_, file_;
  std::size_t pos_ = 0;
  int line_ = 1, tok_line_ = 1;
};

struct TypeInfo {
  int type, dim, n_nodes;
  const char* name;
};

// The types read (dims 0-2) and the volume types named in the message that rejects them.
constexpr TypeInfo kTypes[] = {
    {15, 0, 1, "point"},      {1, 1, 2, "line"},       {8, 1, 3, "line3"},
    {26, 1, 4, "line4"},      {27, 1, 5, "line5"},     {28, 1, 6, "line6"},
    {2, 2, 3, "triangle"},    {3, 2, 4, "quadrangle"}, {9, 2, 6, "tri6"},
    {10, 2, 9, "quad9"},      {16, 2, 8, "quad8"},     {4, 3, 4, "tetrahedron"},
    {5, 3, 8, "hexahedron"},  {6, 3, 6, "prism"},      {7, 3, 5, "pyramid"},
    {11, 3, 10, "tet10"},     {12, 3, 27, "hex27"},    {13, 3, 18, "prism18"},
    {14, 3, 14, "pyramid14"}, {17, 3, 20, "hex20"},    {18, 3, 15, "prism15"},
    {19, 3, 13, "pyramid13"},
};

const TypeInfo* type_info(int type) {
  for (const TypeInfo& t : kTypes)
    if (t.type == type) return &t;
  return nullptr;
}

// The element type's description, or an error naming the line: an unknown type, or a volume.
const TypeInfo* supported_type(Reader& r, int type) {
  const TypeInfo* ti = type_info(type);
  if (!ti)
    r.fail("element type " + std::to_string(type) +
           " is not supported (surface types: 2 triangle, 3 quadrangle, 9 tri6, 10 quad9, "
           "16 quad8)");
  if (ti->dim == 3)
    r.fail("volume elements (type " + std::to_string(type) + ", " + ti->name +
           ") are not supported: a shell needs a surface mesh");
  return ti;
}

using EntityKey = std::pair<int, int>;  // (dim, tag): tags are unique per dimension only

// What the sections hold before physical groups are resolved (sections may come in any order).
struct Raw {
  bool v41 = true, v2 = false;
  std::map<EntityKey, std::string> names;             // (dim, physical tag) -> name
  std::map<EntityKey, std::vector<int>> entity_phys;  // entity -> physical tags
  std::map<int, std::vector<int>> curve_points;       // curve tag -> bounding point tags
  std::unordered_map<long long, int> node_index;      // node tag -> dense index
  std::vector<EntityKey> node_entity;                 // dense index -> entity it lies on
  std::map<EntityKey, std::vector<int>> low_nodes;    // 0D/1D entity -> nodes of its elements
  std::map<int, std::vector<std::array<int, 2>>> curve_edges;  // curve -> line element corners
  std::vector<std::vector<int>> element_phys;  // MSH 2: 2D element -> its physical tags
};

void read_physical_names(Reader& r, Raw& raw) {
  const long long n = r.count("number of physical names");
  for (long long i = 0; i < n; ++i) {
    const int dim = r.int32("physical group dimension");
    if (dim < 0 || dim > 3) r.fail("invalid physical group dimension " + std::to_string(dim));
    const int tag = r.int32("physical tag");
    raw.names[{dim, tag}] = r.quoted("physical group name");
  }
  r.expect("$EndPhysicalNames");
}

void read_entities(Reader& r, Raw& raw) {
  long long n[4];
  for (long long& c : n) c = r.count("number of entities");
  for (int dim = 0; dim < 4; ++dim) {
    for (long long i = 0; i < n[dim]; ++i) {
      const int tag = r.int32("entity tag");
      const int n_box = (dim == 0 && raw.v41) ? 3 : 6;  // 4.1 points have X Y Z, 4.0 a box
      for (int b = 0; b < n_box; ++b) r.real("entity coordinates");
      const long long n_phys = r.count("number of physical tags");
      std::vector<int> phys;
      for (long long k = 0; k < n_phys; ++k) phys.push_back(std::abs(r.int32("physical tag")));
      if (dim > 0) {
        const long long n_bound = r.count("number of bounding entities");
        for (long long k = 0; k < n_bound; ++k) {
          const int b = std::abs(r.int32("bounding entity tag"));  // the sign is orientation
          if (dim == 1) raw.curve_points[tag].push_back(b);
        }
      }
      if (!phys.empty()) raw.entity_phys[{dim, tag}] = std::move(phys);
    }
  }
  r.expect("$EndEntities");
}

void read_nodes(Reader& r, Raw& raw, GmshMesh& m) {
  const long long n_blocks = r.count("number of node blocks");
  const long long n_nodes = r.count("number of nodes");
  const int header_line = r.line();
  if (raw.v41) {
    r.integer("minimum node tag");
    r.integer("maximum node tag");
  }
  m.nodes.reserve(n_nodes);
  m.node_tags.reserve(n_nodes);
  raw.node_entity.reserve(n_nodes);
  raw.node_index.reserve(n_nodes);
  auto add_tag = [&](long long tag, const EntityKey& ent) {
    if (tag <= 0) r.fail("invalid node tag " + std::to_string(tag));
    if (!raw.node_index.emplace(tag, static_cast<int>(raw.node_entity.size())).second)
      r.fail("duplicate node tag " + std::to_string(tag));
    raw.node_entity.push_back(ent);
    m.node_tags.push_back(tag);
  };
  auto read_xyz = [&](int n_param) {
    Vec3 p;
    for (int c = 0; c < 3; ++c) p[c] = r.real("node coordinate");
    for (int c = 0; c < n_param; ++c) r.real("parametric coordinate");
    m.nodes.push_back(p);
  };
  for (long long b = 0; b < n_blocks; ++b) {
    int dim = 0, tag = 0;
    if (raw.v41) {
      dim = r.int32("entity dimension");
      tag = r.int32("entity tag");
    } else {
      tag = r.int32("entity tag");
      dim = r.int32("entity dimension");
    }
    if (dim < 0 || dim > 3) r.fail("invalid entity dimension " + std::to_string(dim));
    const long long parametric = r.integer("parametric flag");
    if (parametric != 0 && parametric != 1)
      r.fail("invalid parametric flag " + std::to_string(parametric) + " (0 or 1)");
    const long long n = r.count("number of nodes in the block");
    const int n_param = parametric ? dim : 0;
    if (raw.v41) {  // all tags of the block, then all coordinates
      for (long long i = 0; i < n; ++i) add_tag(r.integer("node tag"), {dim, tag});
      for (long long i = 0; i < n; ++i) read_xyz(n_param);
    } else {
      for (long long i = 0; i < n; ++i) {
        add_tag(r.integer("node tag"), {dim, tag});
        read_xyz(n_param);
      }
    }
  }
  if (static_cast<long long>(m.nodes.size()) != n_nodes)
    r.fail_at(header_line, "the node blocks hold " + std::to_string(m.nodes.size()) +
                               " nodes, the $Nodes header " + std::to_string(n_nodes));
  r.expect("$EndNodes");
}

void read_elements(Reader& r, Raw& raw, GmshMesh& m) {
  const long long n_blocks = r.count("number of element blocks");
  const long long n_elements = r.count("number of elements");
  const int header_line = r.line();
  if (raw.v41) {
    r.integer("minimum element tag");
    r.integer("maximum element tag");
  }
  long long seen = 0;
  std::vector<int> nodes;
  for (long long b = 0; b < n_blocks; ++b) {
    int dim = 0, tag = 0;
    if (raw.v41) {
      dim = r.int32("entity dimension");
      tag = r.int32("entity tag");
    } else {
      tag = r.int32("entity tag");
      dim = r.int32("entity dimension");
    }
    const int type = r.int32("element type");
    const TypeInfo* ti = supported_type(r, type);
    if (ti->dim != dim)
      r.fail("element type " + std::to_string(type) + " (" + ti->name + ") is " +
             std::to_string(ti->dim) + "D, but its block is on a " + std::to_string(dim) +
             "D entity");
    const long long n = r.count("number of elements in the block");
    seen += n;
    for (long long e = 0; e < n; ++e) {
      const long long etag = r.integer("element tag");
      nodes.clear();
      for (int k = 0; k < ti->n_nodes; ++k) {
        const long long nt = r.integer("node tag");
        const auto it = raw.node_index.find(nt);
        if (it == raw.node_index.end())
          r.fail("element " + std::to_string(etag) + " refers to node " + std::to_string(nt) +
                 ", which is not in $Nodes");
        nodes.push_back(it->second);
      }
      if (dim == 2) {
        m.elements.push_back(GmshMesh::Element{type, etag, nodes, dim, tag});
      } else {
        auto& low = raw.low_nodes[{dim, tag}];
        low.insert(low.end(), nodes.begin(), nodes.end());
        if (dim == 1) raw.curve_edges[tag].push_back({nodes[0], nodes[1]});  // corners first
      }
    }
  }
  if (seen != n_elements)
    r.fail_at(header_line, "the element blocks hold " + std::to_string(seen) +
                               " elements, the $Elements header " + std::to_string(n_elements));
  r.expect("$EndElements");
}

// MSH 2: no entities; "$Nodes" is a count, then "tag x y z" per node. A node lies on no entity
// here (dimension 3 stands for none): curve groups get the nodes of their line elements.
void read_nodes_v2(Reader& r, Raw& raw, GmshMesh& m) {
  const long long n = r.count("number of nodes");
  m.nodes.reserve(n);
  m.node_tags.reserve(n);
  raw.node_entity.reserve(n);
  raw.node_index.reserve(n);
  for (long long i = 0; i < n; ++i) {
    const long long tag = r.integer("node tag");
    if (tag <= 0) r.fail("invalid node tag " + std::to_string(tag));
    if (!raw.node_index.emplace(tag, static_cast<int>(m.nodes.size())).second)
      r.fail("duplicate node tag " + std::to_string(tag));
    Vec3 p;
    for (int c = 0; c < 3; ++c) p[c] = r.real("node coordinate");
    m.nodes.push_back(p);
    m.node_tags.push_back(tag);
    raw.node_entity.push_back({3, 0});
  }
  r.expect("$EndNodes");
}

// MSH 2 elements: "tag type ntags physical elementary [partitions...] nodes...". Each element
// carries its physical group; Gmsh writes an element in several groups once per group, so a 2D
// element with the type, elementary tag and nodes of an earlier one is that element again. The
// 2D groups go to raw.element_phys; a 1D/0D element goes to the entity (dim, physical tag), of
// which that physical tag is the only group.
void read_elements_v2(Reader& r, Raw& raw, GmshMesh& m) {
  const long long n = r.count("number of elements");
  std::map<std::vector<int>, int> seen;  // nodes (then type, elementary tag) -> 2D element index
  std::vector<int> nodes;
  for (long long e = 0; e < n; ++e) {
    const long long etag = r.integer("element tag");
    const int type = r.int32("element type");
    const TypeInfo* ti = supported_type(r, type);
    const long long n_tags = r.count("number of element tags");
    int phys = 0, elementary = 0;
    for (long long k = 0; k < n_tags; ++k) {
      const int t = r.int32("element tag value");
      if (k == 0) phys = std::abs(t);
      if (k == 1) elementary = std::abs(t);
    }
    nodes.clear();
    for (int k = 0; k < ti->n_nodes; ++k) {
      const long long nt = r.integer("node tag");
      const auto it = raw.node_index.find(nt);
      if (it == raw.node_index.end())
        r.fail("element " + std::to_string(etag) + " refers to node " + std::to_string(nt) +
               ", which is not in $Nodes");
      nodes.push_back(it->second);
    }
    if (ti->dim == 2) {
      std::vector<int> key = nodes;
      key.push_back(type);
      key.push_back(elementary);
      const auto [it, added] = seen.emplace(std::move(key), static_cast<int>(m.elements.size()));
      if (added) {
        m.elements.push_back(GmshMesh::Element{type, etag, nodes, 2, elementary});
        raw.element_phys.emplace_back();
      }
      if (phys != 0) raw.element_phys[it->second].push_back(phys);
    } else {
      const EntityKey ent{ti->dim, phys};
      auto& low = raw.low_nodes[ent];
      low.insert(low.end(), nodes.begin(), nodes.end());
      if (ti->dim == 1) raw.curve_edges[phys].push_back({nodes[0], nodes[1]});
      if (phys != 0) raw.entity_phys[ent] = {phys};
    }
  }
  r.expect("$EndElements");
}

void sort_unique(std::vector<int>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

void resolve_groups(const std::string& file, const Raw& raw, GmshMesh& m) {
  auto name_of = [&](int dim, int phys) {
    const auto it = raw.names.find({dim, phys});
    return it != raw.names.end() ? it->second : std::to_string(phys);
  };
  auto declare = [&](const std::string& name, int dim) {
    const auto [it, added] = m.physical_dim.emplace(name, dim);
    if (!added && it->second != dim)
      throw Error(file, "physical group name \"" + name + "\" is used for a " +
                            std::to_string(it->second) + "D and a " + std::to_string(dim) +
                            "D group; give each group its own name");
    if (dim == 2) m.physical_elements[name];
    if (dim <= 1) m.physical_nodes[name];
    if (dim == 1) m.physical_edges[name];
  };
  // Volume groups are ignored: volume elements are rejected anyway.
  for (const auto& [key, name] : raw.names)
    if (key.first <= 2) declare(name, key.first);
  for (const auto& [ent, phys] : raw.entity_phys)
    if (ent.first <= 2)
      for (int p : phys) declare(name_of(ent.first, p), ent.first);
  for (const auto& phys : raw.element_phys)
    for (int p : phys) declare(name_of(2, p), 2);

  auto groups_of = [&](const EntityKey& ent) -> const std::vector<int>* {
    const auto it = raw.entity_phys.find(ent);
    return it == raw.entity_phys.end() ? nullptr : &it->second;
  };
  for (int e = 0; e < static_cast<int>(m.elements.size()); ++e) {
    const auto* phys = raw.v2 ? &raw.element_phys[e] : groups_of({2, m.elements[e].entity_tag});
    if (phys)
      for (int p : *phys) m.physical_elements[name_of(2, p)].push_back(e);
  }

  // Nodes of a curve or point group: those on its entities (a curve's end nodes lie on its
  // bounding points) and those of its line and point elements.
  std::map<int, std::vector<int>> point_nodes;
  for (int n = 0; n < static_cast<int>(raw.node_entity.size()); ++n) {
    const EntityKey& ent = raw.node_entity[n];
    if (ent.first > 1) continue;
    if (ent.first == 0) point_nodes[ent.second].push_back(n);
    if (const auto* phys = groups_of(ent))
      for (int p : *phys) m.physical_nodes[name_of(ent.first, p)].push_back(n);
  }
  for (const auto& [curve, points] : raw.curve_points)
    if (const auto* phys = groups_of({1, curve}))
      for (int p : *phys) {
        auto& dst = m.physical_nodes[name_of(1, p)];
        for (int pt : points) {
          const auto it = point_nodes.find(pt);
          if (it != point_nodes.end()) dst.insert(dst.end(), it->second.begin(), it->second.end());
        }
      }
  for (const auto& [ent, nodes] : raw.low_nodes)
    if (const auto* phys = groups_of(ent))
      for (int p : *phys) {
        auto& dst = m.physical_nodes[name_of(ent.first, p)];
        dst.insert(dst.end(), nodes.begin(), nodes.end());
      }
  for (const auto& [curve, edges] : raw.curve_edges)
    if (const auto* phys = groups_of({1, curve}))
      for (int p : *phys) {
        auto& dst = m.physical_edges[name_of(1, p)];
        dst.insert(dst.end(), edges.begin(), edges.end());
      }
  for (auto& [name, v] : m.physical_elements) sort_unique(v);
  for (auto& [name, v] : m.physical_nodes) sort_unique(v);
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

GmshMesh read_gmsh(const std::filesystem::path& file) {
  const std::string fname = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw Error(fname, "cannot open the mesh file: it does not exist");
  if (std::filesystem::is_directory(file, ec))
    throw Error(fname, "is a directory, not a mesh file");
  if (!std::filesystem::is_regular_file(file, ec))
    throw Error(fname, "is not a regular file (a device or pipe?), not a mesh file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fname, "cannot open the mesh file");
  std::ostringstream buf;
  buf << in.rdbuf();
  Reader r(buf.str(), fname);
  if (r.at_end()) throw Error(fname, "the mesh file is empty");

  const std::string_view first = r.token("$MeshFormat");
  if (first != "$MeshFormat")
    r.fail("not a Gmsh MSH file: expected $MeshFormat, found '" + std::string(first) + "'");
  Raw raw;
  const std::string version(r.token("MSH version"));
  if (version == "4.1") {
    raw.v41 = true;
  } else if (version == "4" || version == "4.0") {
    raw.v41 = false;
  } else if (version == "2" || version == "2.0" || version == "2.1" || version == "2.2") {
    raw.v41 = false;
    raw.v2 = true;
  } else {
    r.fail("MSH version " + version +
           " is not supported (4.1, 4.0 and 2.2 are); save the mesh as MSH 4.1 ASCII (gmsh "
           "-format msh41, or Mesh.MshFileVersion = 4.1 and Mesh.Binary = 0)");
  }
  const long long file_type = r.integer("file type");
  if (file_type == 1)
    r.fail("binary MSH files are not supported; save the mesh as ASCII (Mesh.Binary = 0)");
  if (file_type != 0) r.fail("invalid file type " + std::to_string(file_type) + " (0: ASCII)");
  r.integer("data size");
  r.expect("$EndMeshFormat");

  GmshMesh m;
  bool have_names = false, have_entities = false, have_nodes = false, have_elements = false;
  auto once = [&](bool& seen, const std::string& section) {
    if (seen) r.fail("a second " + section + " section");
    seen = true;
  };
  while (!r.at_end()) {
    const std::string section(r.token("a section"));
    if (section == "$PhysicalNames") {
      once(have_names, section);
      read_physical_names(r, raw);
    } else if (section == "$Entities") {
      if (raw.v2) r.fail("an $Entities section in an MSH 2 file (only MSH 4 has one)");
      once(have_entities, section);
      read_entities(r, raw);
    } else if (section == "$PartitionedEntities") {
      r.fail("partitioned meshes are not supported; save the mesh without partitions");
    } else if (section == "$Nodes") {
      once(have_nodes, section);
      raw.v2 ? read_nodes_v2(r, raw, m) : read_nodes(r, raw, m);
    } else if (section == "$Elements") {
      if (!have_nodes) r.fail("$Elements comes before $Nodes");
      once(have_elements, section);
      raw.v2 ? read_elements_v2(r, raw, m) : read_elements(r, raw, m);
    } else if (section.size() > 1 && section[0] == '$' && section.rfind("$End", 0) != 0) {
      // Sections pdshell does not use ($Comments, $Periodic, $NodeData, ...).
      const std::string end = "$End" + section.substr(1);
      while (r.token(end) != end) {
      }
    } else {
      r.fail("expected a section name ($Name), found '" + section + "'");
    }
  }
  if (!have_nodes) throw Error(fname, "no $Nodes section");
  if (!have_elements) throw Error(fname, "no $Elements section");
  resolve_groups(fname, raw, m);
  return m;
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

Index add_gmsh_part(PointCloud& cloud, const GmshPartSpec& spec) {
  const std::string where = spec.file.string();
  if (!(spec.scale > 0.0) || !std::isfinite(spec.scale))
    throw Error(where, "the scale must be a positive number");
  const GmshMesh mesh = read_gmsh(spec.file);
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

std::vector<Index> add_gmsh_nodes(PointCloud& cloud, const GmshNodeMeshSpec& spec) {
  const std::string where = spec.file.string();
  if (!(spec.scale > 0.0) || !std::isfinite(spec.scale))
    throw Error(where, "the scale must be a positive number");
  const GmshMesh mesh = read_gmsh(spec.file);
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
