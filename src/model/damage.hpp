// Fracture groundwork (docs/model.md §8): the crack-crossing interaction count Nc and pre-existing
// cracks. The breaking itself is ShellModel::break_overstressed_bonds, the load stepping
// solver/quasi_static.cpp, the fragments model/fragments.hpp.
#pragma once
#include "family/bonds.hpp"
#include "points/point_cloud.hpp"

namespace pdshell {

// Nc: directed interactions that cross a crack segment of length Δx on the square lattice of
// cell-centred points with horizon m Δx — a bond crossing the segment's interior counts 1, one
// through an end ½ (docs/model.md §8). Nc(3.015) = 36. The critical bond energy is gc = Gc / Nc.
double crack_interaction_count(double horizon_factor);

// Breaks (μ = 0, both directions) every bond whose segment crosses the crack segment [a, b],
// measured in the bond's tangent plane (the crack lies on the surface). The crack segment is
// closed: a bond through its end point is cut (on a regular grid a tip often lies exactly on a
// bond, e.g. a centre crack of whole cells on a diagonal bond's midpoint), so consecutive
// segments of a polyline crack leave no gap at their common point. Returns the number of
// directed bonds broken.
BondIndex break_bonds_crossing(const PointCloud& cloud, Bonds& bonds, const Vec3& a, const Vec3& b);

}  // namespace pdshell
