// Selections of points (sets, the nearest point, boxes, expressions, mesh ids), as read from a
// case entry and resolved on the point cloud. Every error names the entry's file and key.
#pragma once
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/types.hpp"
#include "geometry/parts.hpp"
#include "points/point_cloud.hpp"

namespace pdshell {

// One of `set`, `at` (the nearest material point), `box` ([min, max] corners), `where` (a
// muParser expression of x, y, z, non-zero where selected), or mesh `nodes` / `elements`.
struct Selection {
  enum class By { set, at, box, where, nodes, elements };
  By by = By::set;
  std::string set;                 // by set: the name as given (or the entry's default)
  bool set_given = false;          // the entry's own `set` key
  Vec3 point = Vec3::Zero();       // at
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  // box
  std::string expression;          // where
  std::vector<long long> ids;      // nodes, elements
  bool has_part = false;           // the entry's `part` key (nodes, elements; pressure, region)
  std::string part;
  Where where;
};

class Selector {
 public:
  Selector(const PointCloud& cloud, const std::vector<MeshIds>& meshes)
      : cloud_(cloud), meshes_(meshes) {}
  std::vector<Index> select(const Selection& s) const;
  // A named set: the exact name, or "<part>.<name>" when the structure has one part; refused
  // (naming the known ones) when there is none, or, with edges_only, when it is not an edge.
  const std::vector<Index>& find_set(const Where& w, const std::string& key,
                                     const std::string& name, bool edges_only) const;
  std::string resolved_set_name(const std::string& name) const;
  Index part_index(const std::string& name) const;  // -1: no such part
  // The selection's `part` key as a part index (-1 when absent), refused when it names none.
  Index part_key(const Selection& s) const;
  // The part an entry is restricted to: its `part` key, or the part whose set it selects
  // (`set: panel` or `set: panel.<name>`); -1 for a selection across parts.
  Index part_of_selection(const Selection& s) const;
  // The muParser expression `expr` (the entry's `key`) of x, y, z and pi at the points `pts`.
  std::vector<double> expression_at(const Where& w, const std::string& key,
                                    const std::string& expr, const std::vector<Index>& pts) const;

 private:
  std::vector<Index> select_ids(const Selection& s) const;
  const PointCloud& cloud_;
  const std::vector<MeshIds>& meshes_;
};

}  // namespace pdshell
