// VTK XML output for ParaView: point clouds with surface cells as .vtu, time series as .pvd.
//
// A .vtu is an UnstructuredGrid whose arrays are zlib-compressed binary in one raw appended
// section, as VTK itself writes (header_type UInt64, compressor vtkZLibDataCompressor): per
// array a header of UInt64 words [number of blocks, uncompressed block size (32 KiB), size of
// the last block if partial (0: full), the compressed size of each block], then the blocks, each
// one zlib stream. Values are Float64 / Int32 as given, cell ids Int64: exact, and compact.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pdshell {

// A per-point real field; values are point-major: values[i * n_components + c].
struct PointField {
  std::string name;
  int n_components;
  std::vector<double> values;  // size == n_points * n_components
};

// A per-point integer field (e.g. ids, flags), one value per point.
struct IntPointField {
  std::string name;
  std::vector<int32_t> values;  // size == n_points
};

// The grid's cells in VTK's layout: types (VTK_VERTEX 1, VTK_TRIANGLE 5, VTK_QUAD 9), the point
// ids of all cells one after another, and each cell's end in `connectivity`.
struct VtuCells {
  std::vector<std::uint8_t> types;
  std::vector<std::int64_t> connectivity;
  std::vector<std::int64_t> offsets;
};

// Writes the grid: the points, their fields and `cells` (none given: one VTK_VERTEX per point,
// so ParaView renders the points). Throws pdshell::Error(path, ...) on size mismatches, empty or
// duplicate names, malformed cells (unknown type, wrong point count, id out of range) or I/O
// failure; validates before writing. Written atomically (see write_file_atomic).
void write_vtu(const std::filesystem::path& path, const std::vector<std::array<double, 3>>& x,
               const std::vector<PointField>& fields,
               const std::vector<IntPointField>& int_fields = {}, const VtuCells& cells = {});

// Writes a ParaView collection: steps are (time, vtu file name relative to the .pvd's folder).
void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& steps);

}  // namespace pdshell
