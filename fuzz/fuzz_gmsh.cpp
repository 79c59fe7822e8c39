// libFuzzer target: the input bytes are a Gmsh .msh file (written to a temporary file, since
// read_gmsh takes a path), read by read_gmsh; a mesh that reads is also imported both ways,
// add_gmsh_part (a point per element: orientation propagation, physical groups, edge sets) and
// add_gmsh_nodes (a point per node, one part of all 2D elements).
//
// Expected outcomes: success or pdshell::Error. Any other exception escapes and aborts:
// libFuzzer keeps the input as a crash.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "geometry/gmsh.hpp"
#include "io/gmsh_reader.hpp"
#include "run/case_build.hpp"
#include "points/point_cloud.hpp"

namespace {
std::filesystem::path mesh_path;

void remove_mesh() {
  std::error_code ec;
  std::filesystem::remove(mesh_path, ec);
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // One file per process (libFuzzer's -jobs/-fork run several), in the temporary folder.
  mesh_path = std::filesystem::temp_directory_path() /
              ("pdshell_fuzz_gmsh_" + std::to_string(::getpid()) + ".msh");
  std::atexit(remove_mesh);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pdshell::set_memory_limit(256e6);
  {
    std::ofstream out(mesh_path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) {
      std::fprintf(stderr, "fuzz_gmsh: cannot write %s\n", mesh_path.c_str());
      std::abort();
    }
  }
  pdshell::GmshMesh mesh;
  try {
    mesh = pdshell::read_gmsh(mesh_path);
  } catch (const pdshell::Error&) {
    return 0;  // malformed or unsupported: expected
  }
  try {
    pdshell::PointCloud cloud;
    pdshell::GmshPartSpec spec;
    spec.file = mesh_path;
    spec.thickness = 0.01;
    pdshell::add_gmsh_part(cloud, mesh, spec);
  } catch (const pdshell::Error&) {
  }
  try {
    pdshell::PointCloud cloud;
    pdshell::GmshNodeMeshSpec spec;
    spec.file = mesh_path;
    spec.default_part.thickness = 0.01;
    pdshell::add_gmsh_nodes(cloud, mesh, spec);
  } catch (const pdshell::Error&) {
  }
  return 0;
}
