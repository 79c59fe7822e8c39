#include "points/point_cloud.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "core/error.hpp"

namespace pdshell {

Index PointCloud::add_point(const Vec3& pos, Index part, Index material, double area,
                            double thickness, const Vec3& normal, const Vec3& tangent,
                            bool is_fictitious) {
  const Index p = n_points();
  x.push_back(pos);
  fictitious.push_back(is_fictitious ? 1 : 0);
  temperature.push_back(0.0);
  owner_point.push_back(p);
  owner_part.push_back(part);
  owner_material.push_back(material);
  owner_area.push_back(area);
  owner_thickness.push_back(thickness);
  owner_normal.push_back(normal.normalized());
  owner_tangent.push_back(tangent.normalized());
  return p;
}

void PointCloud::add_cell(Index part, const std::vector<Index>& pts) {
  if (pts.size() != 3 && pts.size() != 4)
    throw Error("", "internal: a cell has 3 or 4 points, not " + std::to_string(pts.size()));
  cell_type.push_back(pts.size() == 3 ? 5 : 9);
  cell_part.push_back(part);
  cell_points.insert(cell_points.end(), pts.begin(), pts.end());
  cell_offset.push_back(static_cast<Index>(cell_points.size()));
}

void PointCloud::map_cells(const std::vector<Index>& new_point) {
  PointCloud kept;  // only its cell arrays are used
  std::vector<Index> pts;
  for (Index c = 0; c < n_cells(); ++c) {
    pts.clear();
    for (Index k = cell_offset[c]; k < cell_offset[c + 1]; ++k) {
      const Index p = new_point[cell_points[k]];
      if (std::find(pts.begin(), pts.end(), p) != pts.end()) break;
      pts.push_back(p);
    }
    if (static_cast<Index>(pts.size()) == cell_offset[c + 1] - cell_offset[c])
      kept.add_cell(cell_part[c], pts);
  }
  cell_type = std::move(kept.cell_type);
  cell_part = std::move(kept.cell_part);
  cell_offset = std::move(kept.cell_offset);
  cell_points = std::move(kept.cell_points);
}

void PointCloud::finalize() {
  const Index n_own = n_owners();
  std::vector<Index> order(n_own);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](Index a, Index b) { return owner_point[a] < owner_point[b]; });
  auto permute = [&](auto& v) {
    auto old = v;
    for (Index i = 0; i < n_own; ++i) v[i] = old[order[i]];
  };
  permute(owner_point);
  permute(owner_part);
  permute(owner_material);
  permute(owner_area);
  permute(owner_thickness);
  permute(owner_normal);
  permute(owner_tangent);
  owner_offset.assign(n_points() + 1, 0);
  for (Index o = 0; o < n_own; ++o) ++owner_offset[owner_point[o] + 1];
  for (Index p = 0; p < n_points(); ++p) {
    if (owner_offset[p + 1] == 0) throw Error("", "internal: point without a part");
    owner_offset[p + 1] += owner_offset[p];
  }
  if (cell_offset.size() != cell_type.size() + 1 || cell_part.size() != cell_type.size() ||
      cell_offset.back() != static_cast<Index>(cell_points.size()))
    throw Error("", "internal: inconsistent output cells");
  for (Index p : cell_points)
    if (p < 0 || p >= n_points()) throw Error("", "internal: a cell's point is out of range");
}

}  // namespace pdshell
