// A part as the case describes it, ready to be built (its shape's surface, or a mesh already
// read), and the builder that adds it to the point cloud: io/case.cpp reads, this builds.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "geometry/gmsh.hpp"
#include "geometry/surface.hpp"

namespace pdshell {

// A thickness: a number (m) or a random one, uniform in [mean − spread, mean + spread], or
// normal N(mean, spread²) truncated to mean ± 3 spread (draws outside are redrawn); one draw per
// point, in point order, from std::mt19937_64(seed) (core/random.hpp).
struct Thickness {
  double mean = 0.0, spread = 0.0;
  bool random = false, normal = false;
  std::uint64_t seed = 1;
  std::mt19937_64 gen;
  double draw();
};

// A mesh part's ids, for selections by node or element id: the file's tags -> points.
struct MeshIds {
  std::string file;                // as the case gives it, for messages
  bool per_node = false;           // points: nodes
  std::vector<Index> parts;        // the parts made of the mesh
  std::unordered_map<long long, Index> points;
};

struct PartPlan {
  std::string where;       // the part's geometry key ("file: parts.0.geometry"), for errors
  Thickness thickness;     // random: drawn per owner of the generated part, in point order
  bool mesh = false;
  SurfaceSpec surface;     // a generated part (supports included)
  // A mesh part (geometry/gmsh.hpp): the mesh as read, one point per element or per node.
  GmshMesh data;
  bool per_node = false;
  GmshPartSpec elements;   // points: elements
  GmshNodeMeshSpec nodes;  // points: nodes
  std::vector<double> spacing_of;      // per part made: horizon_spacing (0: automatic)
  std::vector<std::string> clamped;    // the clamped (fictitious) 2D groups
  std::vector<std::string> id_groups;  // the node parts' groups, for the id maps
  bool want_ids = false;               // make the id maps (the case selects by id)
  std::string file_given;              // the mesh file as the case gives it
  std::string file_where;              // "…geometry.file", for errors of the mesh
  std::string clamped_where;           // "…geometry.clamped_groups", for warnings
};

// What building parts adds besides the points: fictitious points' fixed DOFs, the supports' sets
// (support name, set name), the mesh parts' id maps, warnings.
struct PartOutputs {
  std::vector<std::pair<Index, std::vector<int>>>& layer_dofs;
  std::vector<std::pair<std::string, std::string>>& support_sets;
  std::vector<MeshIds>& meshes;
  std::vector<std::string>& warnings;
};

// Adds the part to `cloud`. Errors of the builders name plan.where (or file_where).
void add_part(PointCloud& cloud, PartPlan& plan, PartOutputs& out);

}  // namespace pdshell
