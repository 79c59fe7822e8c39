// Joining parts (docs/model.md §7): coincident points of different parts become one joint point with
// an owner in each part (the duplicate is removed), so a joint point has one set of 6 DOFs.
#pragma once
#include <vector>

#include "points/point_cloud.hpp"

namespace pdshell {

// Merges points of different parts closer than `tol` [m] into the earlier point. Remaps owners,
// named sets (duplicates removed), `layer_dofs` and `ghosts`. Returns the number of joint points.
// `old_to_new`, if given, gets the new index of every old point. Call before
// PointCloud::finalize().
Index join_parts(PointCloud& cloud, double tol,
                 std::vector<std::pair<Index, std::vector<int>>>* layer_dofs,
                 std::vector<Ghost>* ghosts, std::vector<Index>* old_to_new = nullptr);

}  // namespace pdshell
