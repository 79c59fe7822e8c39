#include "io/gmsh_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>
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

}  // namespace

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

}  // namespace pdshell
