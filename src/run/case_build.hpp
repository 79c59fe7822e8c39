// A case built from its specs: the parts (geometry/parts.hpp), joined and numbered, the per-DOF
// loads and constraints, regions and temperatures (loads/loads.hpp), the probes' points.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/gmsh.hpp"
#include "io/case.hpp"
#include "io/gmsh_reader.hpp"

namespace pdshell {

Case build_case(CaseSpec spec);
// read_case_spec then build_case.
Case read_case(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
Case read_case_text(const std::string& text, const std::string& file,
                    const std::vector<std::string>& overrides = {});

// The mesh builders of geometry/gmsh.hpp on the mesh in spec.file (read_gmsh, then build).
inline Index add_gmsh_part(PointCloud& cloud, const GmshPartSpec& spec) {
  return add_gmsh_part(cloud, read_gmsh(spec.file), spec);
}
inline std::vector<Index> add_gmsh_nodes(PointCloud& cloud, const GmshNodeMeshSpec& spec) {
  return add_gmsh_nodes(cloud, read_gmsh(spec.file), spec);
}

}  // namespace pdshell
