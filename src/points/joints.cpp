#include "points/joints.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "core/error.hpp"

namespace pdshell {

Index join_parts(PointCloud& cloud, double tol,
                 std::vector<std::pair<Index, std::vector<int>>>* layer_dofs,
                 std::vector<Ghost>* ghosts, std::vector<Index>* old_to_new) {
  const Index n = cloud.n_points();
  if (old_to_new) {
    old_to_new->resize(n);
    for (Index p = 0; p < n; ++p) (*old_to_new)[p] = p;
  }
  if (cloud.parts.size() < 2 || n == 0) return 0;
  // Part of each point (before joining every point has exactly one owner).
  // Points that already have several owners (joint points of an imported mesh) are left alone.
  std::vector<Index> part_of(n, -1), n_owners(n, 0);
  for (Index o = 0; o < cloud.n_owners(); ++o) {
    part_of[cloud.owner_point[o]] = cloud.owner_part[o];
    ++n_owners[cloud.owner_point[o]];
  }
  // Hash grid with cell size tol: a point looks in its cell and the 26 around it.
  auto key = [tol](const Vec3& x, int di, int dj, int dk) {
    const std::int64_t i = static_cast<std::int64_t>(std::floor(x[0] / tol)) + di;
    const std::int64_t j = static_cast<std::int64_t>(std::floor(x[1] / tol)) + dj;
    const std::int64_t k = static_cast<std::int64_t>(std::floor(x[2] / tol)) + dk;
    return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
  };
  std::unordered_multimap<std::int64_t, Index> grid;
  std::vector<Index> target(n);
  Index n_joint = 0;
  for (Index p = 0; p < n; ++p) {
    target[p] = p;
    if (n_owners[p] > 1) continue;
    Index found = -1;
    for (int di = -1; di <= 1 && found < 0; ++di)
      for (int dj = -1; dj <= 1 && found < 0; ++dj)
        for (int dk = -1; dk <= 1 && found < 0; ++dk) {
          auto range = grid.equal_range(key(cloud.x[p], di, dj, dk));
          for (auto it = range.first; it != range.second; ++it) {
            const Index q = it->second;
            if (part_of[q] != part_of[p] && (cloud.x[q] - cloud.x[p]).norm() <= tol &&
                cloud.fictitious[q] == cloud.fictitious[p]) {
              found = q;
              break;
            }
          }
        }
    if (found >= 0) {
      target[p] = target[found];
      ++n_joint;
      continue;
    }
    grid.insert({key(cloud.x[p], 0, 0, 0), p});
  }
  if (n_joint == 0) return 0;
  // Compact: surviving points keep their order.
  std::vector<Index> new_index(n, -1);
  Index m = 0;
  for (Index p = 0; p < n; ++p)
    if (target[p] == p) new_index[p] = m++;
  auto map = [&](Index p) { return new_index[target[p]]; };
  if (old_to_new)
    for (Index p = 0; p < n; ++p) (*old_to_new)[p] = map(p);
  std::vector<Vec3> x(m);
  std::vector<std::uint8_t> fict(m);
  std::vector<double> temp(m);
  for (Index p = 0; p < n; ++p)
    if (target[p] == p) x[new_index[p]] = cloud.x[p], fict[new_index[p]] = cloud.fictitious[p],
                        temp[new_index[p]] = cloud.temperature[p];
  cloud.x = std::move(x);
  cloud.fictitious = std::move(fict);
  cloud.temperature = std::move(temp);
  for (auto& op : cloud.owner_point) op = map(op);
  {
    std::vector<Index> new_point(n);
    for (Index p = 0; p < n; ++p) new_point[p] = map(p);
    cloud.map_cells(new_point);
  }
  for (auto& [name, pts] : cloud.sets) {
    const bool has_len = cloud.edge_lengths.count(name) > 0;
    std::vector<double>* len = has_len ? &cloud.edge_lengths[name] : nullptr;
    const bool has_off = cloud.edge_offsets.count(name) > 0;
    std::vector<Vec3>* off = has_off ? &cloud.edge_offsets[name] : nullptr;
    std::vector<Index> out;
    std::vector<double> out_len;
    std::vector<Vec3> out_off;
    std::unordered_map<Index, std::size_t> seen;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Index q = map(pts[i]);
      auto it = seen.find(q);
      if (it != seen.end()) {  // both copies were on the edge: one point, the longer length
        if (len && (*len)[i] > out_len[it->second]) {
          out_len[it->second] = (*len)[i];
          if (off) out_off[it->second] = (*off)[i];
        }
        continue;
      }
      seen[q] = out.size();
      out.push_back(q);
      if (len) out_len.push_back((*len)[i]);
      if (off) out_off.push_back((*off)[i]);
    }
    pts = std::move(out);
    if (len) *len = std::move(out_len);
    if (off) *off = std::move(out_off);
  }
  if (layer_dofs) {
    std::unordered_map<Index, std::vector<int>> merged;
    for (auto& [p, dofs] : *layer_dofs) {
      auto& d = merged[map(p)];
      d.insert(d.end(), dofs.begin(), dofs.end());
    }
    layer_dofs->clear();
    for (auto& [p, d] : merged) {
      std::sort(d.begin(), d.end());
      d.erase(std::unique(d.begin(), d.end()), d.end());
      layer_dofs->push_back({p, d});
    }
    std::sort(layer_dofs->begin(), layer_dofs->end());
  }
  if (ghosts) {
    for (auto& g : *ghosts) {
      g.point = map(g.point);
      g.partner = map(g.partner);
    }
    std::sort(ghosts->begin(), ghosts->end(),
              [](const Ghost& a, const Ghost& b) { return a.point < b.point; });
    // A mirrored layer point shared by two parts, or also a fixed layer point of another part,
    // has no one partner. A clamp's layer (every DOF antisymmetric) then becomes a fixed layer
    // point (all six DOFs held: the seed's clamp there); any other mirror is refused.
    std::unordered_set<Index> held;
    if (layer_dofs)
      for (const auto& [p, d] : *layer_dofs)
        if (d.size() == kDofsPerPoint) held.insert(p);
    std::vector<Ghost> kept;
    std::vector<Index> to_fix;
    for (std::size_t i = 0; i < ghosts->size();) {
      std::size_t e = i;
      while (e < ghosts->size() && (*ghosts)[e].point == (*ghosts)[i].point) ++e;
      const bool shared = e - i > 1 || held.count((*ghosts)[i].point) > 0;
      if (!shared) {
        kept.push_back((*ghosts)[i]);
      } else {
        for (std::size_t k = i; k < e; ++k)
          if (!(*ghosts)[k].antisymmetric() || !layer_dofs)
            throw Error("parts", "a mirrored layer point is shared by two parts; use fixed layers there");
        if (!held.count((*ghosts)[i].point)) to_fix.push_back((*ghosts)[i].point);
      }
      i = e;
    }
    *ghosts = std::move(kept);
    for (Index p : to_fix) layer_dofs->push_back({p, {0, 1, 2, 3, 4, 5}});
    if (!to_fix.empty()) std::sort(layer_dofs->begin(), layer_dofs->end());
  }
  return n_joint;
}

}  // namespace pdshell
