// Reading Gmsh meshes: ASCII MSH 4.1, 4.0 and 2.2 files into a GmshMesh (geometry/gmsh.hpp),
// from which geometry/ builds the points. Only the file format lives here.
#pragma once
#include <filesystem>
#include <vector>

#include "geometry/gmsh.hpp"

namespace pdshell {

// Reads an ASCII MSH 4.1 / 4.0 / 2.2 file. Throws Error("<file>:<line>", reason) on anything
// malformed or unsupported (binary files, other versions, partitioned MSH 4 meshes, volume
// elements, higher-order types beyond those of geometry/gmsh.hpp); Error("<file>", reason) for
// missing sections. MSH 2 (2.0-2.2) has no entities: each element names its physical group (an
// element written once per group it is in is one element), a 1D/0D group has the nodes of its
// line/point elements, and entity_tag is the element's elementary tag. A 2.2 file and the 4.1
// file Gmsh writes of the same model give the same GmshMesh when every node of a curve or point
// group is a node of its line or point elements (always so in Gmsh's output).
GmshMesh read_gmsh(const std::filesystem::path& file);

}  // namespace pdshell
