// Loads, constraints, regions, temperatures and initial velocities as the case describes them
// (plain specs, read by io/case.cpp), and their resolution on the point cloud into the per-DOF
// and per-point arrays the solvers see. The case reader resolves them once, in this order (a
// later step sees what the earlier ones changed):
//   1. regions (thickness, material, no-fail zones: gravity then weighs the changed owners),
//   2. temperatures (per-point ΔT of every entry; the constant ones set the cloud's field),
//   3. loads, then constraints, each in the order of its list (an entry with its own history
//      opens a load channel; a constrained DOF takes the last entry's value),
//   4. initial velocities (explicit runs), and the probes' points (io/case.cpp).
// The consistent in-plane edge loads wait for the model (solver/edge_loads.hpp).
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "geometry/parts.hpp"
#include "loads/selection.hpp"
#include "solver/edge_loads.hpp"
#include "solver/explicit.hpp"
#include "solver/static_problem.hpp"

namespace pdshell {

using History = std::vector<std::pair<double, double>>;  // (time, factor)

struct LoadSpec {
  enum class Kind { edge_load, pressure, point_force, body_force, gravity, fluid_inertia };
  Kind kind = Kind::point_force;
  Where where;
  Selection selection;            // every kind but edge_load
  std::string edge;               // edge_load: the edge set
  Vec3 vector = Vec3::Zero();     // force per length, body force [N/m²], gravity or fluid
                                  // acceleration [m/s²], point force [N]
  Vec3 moment = Vec3::Zero();     // point_force [N m]
  double value = 0.0;             // pressure [Pa], fluid density [kg/m³]
  bool acts_at_edge = false;      // edge_load: on the edge line (else the edge row's points)
  bool in_plane_consistent = false;  // edge_load: the in-plane part as MembraneEdgeLoad
  bool has_history = false;       // its own load channel (quasi-static)
  History history;
};

struct ConstraintSpec {
  Where where;
  Selection selection;
  std::vector<int> dofs;
  double value = 0.0;
  bool has_history = false;
  History history;
};

struct RegionSpec {
  Where where;
  Selection selection;
  bool has_thickness = false;
  Thickness thickness;
  double thickness_factor = 1.0;
  Index material = -1;            // a material of the cloud (-1: unchanged)
  bool no_fail = false;           // breakable: false
};

struct TemperatureSpec {
  Where where;
  bool selected = false;          // else every point (fictitious ones too: their bonds see T)
  Selection selection;
  bool has_value = true;          // value, else expression
  double value = 0.0;
  std::string expression;
  History history;
  bool step = false;
};

struct VelocitySpec {
  Where where;
  Selection selection;
  Vec3 velocity = Vec3::Zero(), angular = Vec3::Zero();
};

// What loads and constraints write: the case's arrays (sized to the cloud's DOFs).
struct LoadTargets {
  const PointCloud& cloud;
  std::vector<double>& f_ext;
  std::vector<std::uint8_t>& fixed;
  std::vector<double>& prescribed;
  std::vector<LoadChannel>& channels;
  std::vector<MembraneEdgeLoad>& membrane_edge_loads;
  std::vector<std::string>& support_names;
  std::vector<int>& support_of;
};

void apply_region(const Selector& sel, PointCloud& cloud, RegionSpec& region);
std::vector<TemperatureLoad> resolve_temperatures(const Selector& sel, const PointCloud& cloud,
                                                  const std::vector<TemperatureSpec>& specs);
void apply_load(const Selector& sel, LoadTargets& t, const LoadSpec& load);
void apply_constraint(const Selector& sel, LoadTargets& t, const ConstraintSpec& constraint);
// Sets the selected points' DOFs of `v` (per global DOF [m/s, rad/s]), entry by entry.
void apply_initial_velocity(const Selector& sel, const std::vector<VelocitySpec>& specs,
                            std::vector<double>& v);

}  // namespace pdshell
