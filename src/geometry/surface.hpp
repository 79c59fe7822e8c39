// Parametric surface patches r(s, t): the one generator behind plates, cylindrical panels,
// surfaces of revolution and user expressions (docs/model.md §6: every point carries its frame).
//
// ns × nt cell-centred points in parameter space; point area = |r_s × r_t| Δs Δt (surface
// metric), normal = r_s × r_t / |·| (optionally flipped), first tangent = r_s / |r_s|.
// Fictitious layers continue the surface beyond an edge (ceil(m) layers, at least δ wide) and
// fix the DOFs listed for that edge. A closed direction (full revolution) has no seam gap and
// no duplicated points, and its edges cannot carry layers.
#pragma once
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "points/point_cloud.hpp"

namespace pdshell {

struct EdgeSupport {
  std::string edge;        // one of the surface's four edge names
  std::vector<int> dofs;   // fixed layers: DOFs fixed to zero (0..5 = ux..rz); all six = clamped
  // Mirrored layers (when true): each layer point copies the material point mirrored across the
  // edge, `dofs` antisymmetrically (so they vanish on the edge) and the others symmetrically
  // (free). A diaphragm across the axis x is mirror {uy, uz, rx}; a symmetry plane normal to x
  // is mirror {ux, ry, rz}.
  bool mirror = false;
  // A mirrored clamp (every DOF antisymmetric) whose image continues a clamped Kirchhoff field
  // evenly (Ghost::coupling): set for the shear correction (ModelOptions::shear_correction).
  bool even_clamp_image = false;
};



struct SurfaceSpec {
  std::string name = "surface";
  std::function<Vec3(double, double)> r;  // the map (s, t) -> position [m]
  // ∂r/∂s and ∂r/∂t where they are known exactly (the plate: its two axes); empty: central
  // differences of r. Exact tangents give a plate exactly equal areas (to the last bit), which
  // the force kernel's one-area path needs; differences leave ~1e-11 of scatter.
  std::function<std::pair<Vec3, Vec3>(double, double)> tangents;
  double s0 = 0, s1 = 1, t0 = 0, t1 = 1;  // parameter ranges
  int ns = 0, nt = 0;                     // cells along s and t
  bool closed_s = false, closed_t = false;
  bool flip_normal = false;
  // Names of the edges s = s0, s = s1, t = t0, t = t1.
  std::array<std::string, 4> edge_names = {"s_min", "s_max", "t_min", "t_max"};
  double thickness = 0.0;
  Index material = 0;
  double horizon_factor = kDefaultHorizonFactor;
  double spacing = 0.0;  // Δx for the horizon; 0: area-weighted mean of max(|r_s|Δs, |r_t|Δt)
  std::vector<EdgeSupport> supports;
};

// Adds the patch as a new part. Sets: "<name>" (material points), "<name>.<edge>" (the edge row,
// with its edge length per point), "<name>.fictitious", "<name>.<edge>.layers" (the layer points
// beyond a supported edge; a corner's go with its s edge). Returns the part index.
// Fills `fixed_dofs` (fixed layer points and their fixed DOFs) and `ghosts` (mirrored layers).
Index add_surface(PointCloud& cloud, const SurfaceSpec& spec,
                  std::vector<std::pair<Index, std::vector<int>>>* fixed_dofs,
                  std::vector<Ghost>* ghosts);

}  // namespace pdshell
