// The built-in surfaces as parametric patches (geometry/surface.hpp): each shape's plain
// description, as the case reader (io/case.cpp) has validated it, and the function that turns
// it into the patch's map r(s, t), parameter ranges, cell counts, edge names and orientation.
// Material, thickness, horizon and supports are the caller's (SurfaceSpec's other fields).
#pragma once
#include <array>
#include <functional>
#include <stdexcept>
#include <string>

#include "geometry/surface.hpp"

namespace pdshell {

// One degree in radians (the shapes take their angles in degrees).
constexpr double kDegree = 3.14159265358979323846 / 180.0;

// A flat rectangle: length along axis1, width along axis2 (made orthonormal), nx × ny cells.
// row_s / row_t: a row of points on the edge itself instead of half a cell inside it, +1 at the
// s = 0 (left) / t = 0 (bottom) edge, −1 at the opposite one, 0 none (to join another part there).
// Edges: left, right, bottom, top.
struct PlateShape {
  double length = 0.0, width = 0.0;
  int nx = 0, ny = 0;
  Vec3 origin = Vec3::Zero(), axis1 = Vec3::UnitX(), axis2 = Vec3::UnitY();
  int row_s = 0, row_t = 0;
};
void plate_surface(const PlateShape& shape, SurfaceSpec& sp);

// A cylindrical panel of `radius` about `axis` through `origin`, `length` along the axis, the
// angle [angle0, angle1] in degrees measured from `reference` (made normal to the axis) toward
// axis × reference; n_axial × n_hoop cells; 360° is a closed tube. Edges: axial_min, axial_max,
// angle_min, angle_max. Normals outward (or inward).
struct CylinderPanelShape {
  double radius = 0.0, length = 0.0, angle0 = 0.0, angle1 = 360.0;
  int n_axial = 0, n_hoop = 0;
  Vec3 origin = Vec3::Zero(), axis = Vec3::UnitX(), reference = Vec3::UnitY();
  bool outward = true;
};
void cylinder_panel_surface(const CylinderPanelShape& shape, SurfaceSpec& sp);

// A surface of revolution about z: the profile t -> (r(t), z(t)) (its first two components),
// phi in [phi0, phi1] degrees (360: closed), t in [t0, t1], n_phi × n_t cells. Edges: phi_min,
// phi_max, t_min, t_max.
struct RevolutionShape {
  std::string r, z;  // muParser expressions of t (and pi)
  double phi0 = 0.0, phi1 = 360.0, t0 = 0.0, t1 = 1.0;
  int n_phi = 0, n_t = 0;
  bool flip_normal = false;
};
void revolution_surface(const RevolutionShape& shape, SurfaceSpec& sp);

// A user map (s, t) -> (x, y, z) on [s0, s1] × [t0, t1], ns × nt cells. Edges: s_min, s_max,
// t_min, t_max.
struct ParametricShape {
  std::array<std::string, 3> xyz;  // muParser expressions of s, t (and pi)
  double s0 = 0.0, s1 = 1.0, t0 = 0.0, t1 = 1.0;
  int ns = 0, nt = 0;
  bool closed_s = false, closed_t = false, flip_normal = false;
};
void parametric_surface(const ParametricShape& shape, SurfaceSpec& sp);

// An expression of a shape that muParser cannot parse or evaluate: `which` of the three (x, y,
// z; or r, z of a profile), muParser's message in what().
struct ExpressionError : std::runtime_error {
  ExpressionError(int which, const std::string& message)
      : std::runtime_error(message), which(which) {}
  int which;
};
// Three muParser expressions of the variables `vs`, `vt` and the constant pi as a map
// (s, t) -> (e0, e1, e2); each is evaluated once at (0, 0) here, and the first that fails
// throws ExpressionError. revolution_surface and parametric_surface make their maps with it.
std::function<Vec3(double, double)> expression_map(const std::array<std::string, 3>& expressions,
                                                   const std::string& vs, const std::string& vt);

}  // namespace pdshell
