// In-plane line loads on an edge of a flat part, distributed as the boundary forces of the
// uniform membrane state they induce (docs/model.md §4). A line load p on an edge row's points
// alone (the seed's way) is a load concentrated half a cell inside the edge, which the truncated
// families near the edge carry into the body through a disturbed layer: a small, edge-long
// (hence slowly decaying) error in the membrane field, first order in Δx (flat §7.1 at 150²:
// u2 0.59 %, N22 1.66 % of CalculiX away from the edges). Instead, the uniform membrane state
// with N·n = p (n the edge's outward normal, no stress along the edge) is applied as a
// displacement field u = ε x; minus its internal forces on the points within two horizons of the
// edge (where a homogeneous field has any: nowhere else for a complete family) are the loads
// that hold exactly that state in equilibrium there. Scaled to the load's resultant p × length
// (which they meet to round-off on a straight edge: the test checks it).
#pragma once
#include <vector>

#include "core/types.hpp"
#include "model/shell_model.hpp"
#include "solver/static_problem.hpp"

namespace pdshell {

struct MembraneEdgeLoad {
  std::vector<Index> edge;      // the edge row's points
  Index part = 0;               // the part the edge belongs to
  Vec3 load = Vec3::Zero();     // in-plane force per length [N/m], global axes
  Vec3 normal = Vec3::Zero();   // the edge's outward in-plane unit normal
  double length = 0.0;          // the edge's length [m] (Σ of its points' edge lengths)
  int channel = -1;             // the case's load channel (own history), −1: the case's f_ext
};

// Adds each load's forces (and moments) to f_ext, or to its channel's f_ext (size
// model.n_dofs()), and returns the largest relative mismatch |R − p L| / |p L| of the unscaled
// boundary forces R (round-off on a flat part's straight edge). The model must be whole (not
// distributed); `channels` may be null where no load has one.
double add_membrane_edge_loads(const ShellModel& model, const std::vector<MembraneEdgeLoad>& loads,
                               std::vector<double>& f_ext, std::vector<LoadChannel>* channels);

}  // namespace pdshell
