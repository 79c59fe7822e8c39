// Families in compressed-row form: owner k's bonds are offset[k]..offset[k+1]; a bond's id is its
// position, and every per-bond quantity is a parallel array indexed by it.
// Families are full (both directions stored), so a point's force loop writes only to itself.
#pragma once
#include <vector>

#include "core/types.hpp"
#include "points/point_cloud.hpp"

namespace pdshell {

struct Bonds {
  std::vector<BondIndex> offset;  // owner -> first bond, size n_owners + 1
  std::vector<Index> nbr;         // neighbour owner (same part)
  std::vector<double> xi;         // reference bond length |x_j - x_k| [m]
  std::vector<double> inv_xi;     // 1 / xi (the force kernel multiplies: no division per bond)
  // Bond-frame unit vectors (docs/model.md §2, §6), 3 per bond: t = in-plane bond direction (bond
  // vector projected on the bond frame's tangent plane), n = bond normal; p = n x t.
  std::vector<double> t;
  std::vector<double> n;
  std::vector<std::uint8_t> intact;  // mu: 1 intact, 0 broken (irreversible)
  std::vector<double> weight;        // bond-sum weight ω (1; lattice correction, symmetric)
  // Dilatation weight ν_kj of the surface correction's dilatation fit, directed: bond i of k's
  // family weighs j in k's own θ_k; dil_weight_rev[i] is the reverse bond's ν_jk (j's θ_j, read
  // by the Π forces). Both empty: every ν = 1 (ModelOptions::dilatation_correction).
  std::vector<double> dil_weight;
  std::vector<double> dil_weight_rev;

  BondIndex n_bonds() const { return static_cast<BondIndex>(nbr.size()); }
};

// Builds the families of all owners: owners of the same part within that part's horizon
// (plus a relative tolerance of 1e-9 so that the lattice shell at exactly delta is kept), and
// owners of another part whose normal is within `join_angle_deg` of this one's (parts that
// continue each other smoothly, e.g. coplanar neighbours), within the larger of the two horizons.
// Parts meeting at an angle interact only through shared joint points (docs/model.md §7).
// Uses a uniform cell list; never all pairs. Throws pdshell::Error on degenerate frames.
Bonds build_bonds(const PointCloud& cloud, double join_angle_deg = 5.0);

}  // namespace pdshell
