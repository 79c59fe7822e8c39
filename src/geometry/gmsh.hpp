// Points from Gmsh surface meshes, as io/gmsh_reader.hpp reads them (MSH 4.1, 4.0 and 2.2,
// ASCII, into a GmshMesh): one material point per element (add_gmsh_part), or one per node with
// several joined parts (add_gmsh_nodes, below). Abaqus and Exodus meshes are converted to MSH 4.1
// by tools/convert_mesh.py (sets become physical groups: element sets 2D groups, node sets curve
// groups of exactly their nodes).
//
// Supported elements: triangles (type 2), quadrangles (3) and the second-order tri6 (9), quad9 (10)
// and quad8 (16), of which only the corner nodes are used (a curved element becomes its chord
// element). Line (1, 8, 26-28) and point (15) elements only mark physical curves and points.
//
// Each 2D element becomes one material point:
//   position = mean of the corner nodes;
//   area     = element area (a quad as the two triangles (0,1,2), (0,2,3));
//   normal   = unit normal (a quad's is the area-weighted mean of its two triangles'), oriented
//              consistently over each connected piece of the surface (see GmshPartSpec);
//   tangent  = the first edge (corner 0 -> 1) projected on the tangent plane, made unit.
// Part spacing: dx = mean over all elements of sqrt(element area), i.e. the side of the square
// each point stands for — exactly the side for square elements, and for any element type the
// value for which a horizon m dx holds as many points as on a square grid of the same density.
#pragma once
#include <array>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "points/point_cloud.hpp"

namespace pdshell {

// What a .msh file holds, with node tags mapped to dense indices 0..n-1 in file order.
struct GmshMesh {
  struct Element {
    int type = 0;            // Gmsh element type: 2, 3, 9, 10 or 16
    long long tag = 0;       // element tag in the file (for messages)
    std::vector<int> nodes;  // dense node indices in Gmsh order (corners first)
    int entity_dim = 2, entity_tag = 0;
  };
  std::vector<Vec3> nodes;        // coordinates as in the file
  std::vector<long long> node_tags;  // the file's tag of each node
  std::vector<Element> elements;  // 2D elements only, in file order
  // Physical groups by name ("<tag>" for a group without a $PhysicalNames entry). A name is used
  // by one dimension only.
  std::map<std::string, std::vector<int>> physical_elements;  // 2D group -> element indices
  std::map<std::string, std::vector<int>> physical_nodes;     // 1D/0D group -> node indices
  // 1D group -> corner node pairs of its line elements (empty when the file has none).
  std::map<std::string, std::vector<std::array<int, 2>>> physical_edges;
  std::map<std::string, int> physical_dim;  // group -> 0, 1 or 2
};

// Number of corner nodes (3 or 4) of a supported 2D element type; 0 for any other type.
int gmsh_corner_count(int type);

// Selections by id: file tag -> point index of the points add_gmsh_part (`per_node` false:
// element tags) or add_gmsh_nodes (true: node tags) made of `mesh`, the points first..end-1 of
// `cloud` in the order the builders add them (elements in file order; the nodes of the parts'
// elements in file order). `groups`: the 2D groups of add_gmsh_nodes' parts (empty: all
// elements). A node of no such element has no point. Throws Error(where) if the points do not
// match the mesh (not made from it with this `scale`).
std::unordered_map<long long, Index> gmsh_tag_points(const GmshMesh& mesh, bool per_node,
                                                     const std::vector<std::string>& groups,
                                                     const PointCloud& cloud, Index first,
                                                     Index end, double scale,
                                                     const std::string& where);

struct GmshPartSpec {
  std::string name = "mesh";
  std::filesystem::path file;  // the mesh's file (for messages)
  double thickness = 0.0;  // [m]
  Index material = 0;
  double horizon_factor = kDefaultHorizonFactor;
  // Orientation: normals are first made consistent by propagation across edges shared by exactly
  // two elements (each piece so connected takes the orientation of its first element in the
  // file; a non-orientable piece is an Error; a T-junction edge separates pieces); if this point is
  // given, each piece is then flipped so that most of its area (area-weighted vote) has normals
  // pointing away from it, e.g. a point on a cylinder's axis for outward normals. In model
  // coordinates [m], i.e. after `scale`.
  Vec3 orientation_point = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  // 2D physical groups whose elements become fictitious (clamped boundary-layer) points.
  std::vector<std::string> fictitious_groups;
  double scale = 1.0;  // coordinates are multiplied by this (e.g. 1e-3 for a mesh in mm)
};

// Adds the mesh as a new part; returns the part index. Named sets:
//   "<name>"            all real points;
//   "<name>.fictitious" the points of the fictitious groups;
//   "<name>.G"          every 2D physical group G: its element points (real or fictitious);
//   "<name>.E"          every 1D physical group E: the real points whose element has an edge on
//                       the curve, with edge_lengths = the length of that element's edge(s) on
//                       it [m], so a line load p [N/m] gives p * length per point.
// An element edge lies on E if it is one of E's line elements; for a file without line elements
// on E, if both its corner nodes are nodes of E. 0D groups make no sets.
Index add_gmsh_part(PointCloud& cloud, const GmshMesh& mesh, const GmshPartSpec& spec);

// ---- Per-node import: one material point per mesh node; several parts with joint points. ----
//
// The mesh's 2D physical groups are split into parts (e.g. a skin and its stringers, meeting
// along lines whose nodes they share). Each node used by a part's elements is a point of that
// part; a node used by elements of several parts is ONE joint point with one owner per part.
// Per (node, part) owner:
//   area    = sum over the part's elements at the node of (element area / its corner count), so
//             the owners of a part add up to the part's mesh area (clamped elements included);
//   normal  = the area-weighted mean of those elements' normals, made unit; the element normals
//             are oriented per part as in GmshPartSpec (propagation across edges shared by two
//             elements of the part, so a part's normals continue across a junction with another
//             part; then `orientation_point`, if given). A node whose normals cancel (a fold) is
//             an Error: split the mesh there into parts;
//   tangent = the first edge (corner 0 -> 1) of the part's first element (file order) at the
//             node, projected on the node's tangent plane and made unit.
// Part spacing: the mean over the part's elements (clamped included) of sqrt(element area), as
// in add_gmsh_part. The part's horizon factor is the spec's.
//
// Clamping: `clamped_groups` are 2D groups that must also be listed in the `groups` of one part
// (with `parts` empty, they are in the single part anyway); their elements belong to that part.
// A node all of whose elements (in every part it is in) are clamped elements is a fictitious
// point; the caller fixes all its DOFs. A node with at least one non-clamped element is a real
// point (its area includes its clamped elements' share, so the points are the quadrature of
// the whole meshed surface).
//
// Named sets (points in ascending order):
//   "<part>"            the part's real points (joint points are in each of their parts' sets);
//   "<part>.fictitious" its fictitious points;
//   "<part>.G"          every 2D group G with elements in the part: the nodes of those elements;
//   "<part>.E"          every 1D group E (a curve) with real points of the part on it: those
//                       points, with edge_lengths = half the length of each adjacent curve
//                       segment whose two nodes are both in the part (a line load p [N/m] gives
//                       p x length); a node touched by no such segment has length 0;
//   "E"                 every 1D group E, part-independent: all real points on the curve, each
//                       segment's half lengths counted once. E must not be named like a part,
//                       an existing set, or "all".
// A curve's segments are its line elements; without line elements, the element edges (of all
// the parts) whose two nodes are nodes of E. 0D groups make no sets. Elements in no part are
// ignored; an element in two parts is an Error.
struct GmshNodePartSpec {  // one pdshell part from one or more 2D physical groups
  std::string name;
  std::vector<std::string> groups;  // 2D physical groups; empty: every 2D element (single part)
  double thickness = 0.0;           // [m], > 0
  Index material = 0;
};

struct GmshNodeMeshSpec {
  std::filesystem::path file;  // the mesh's file (for messages)
  double scale = 1.0;  // coordinates are multiplied by this
  double horizon_factor = kDefaultHorizonFactor;
  Vec3 orientation_point = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());  // [m]
  // The parts, in order; if empty: the single part `default_part` (named "mesh" if its name is
  // empty), holding the elements of its groups, or all 2D elements if it lists none.
  std::vector<GmshNodePartSpec> parts;
  GmshNodePartSpec default_part{"mesh", {}, 0.0, 0};
  std::vector<std::string> clamped_groups;  // see "Clamping" above
};

// Adds the parts of the mesh; returns their part indices (in spec order).
std::vector<Index> add_gmsh_nodes(PointCloud& cloud, const GmshMesh& mesh,
                                  const GmshNodeMeshSpec& spec);

}  // namespace pdshell
