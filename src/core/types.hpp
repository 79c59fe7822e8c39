// Scalar, index and small-vector types shared by every layer.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace pdshell {

using Vec3 = Eigen::Vector3d;
using Index = std::int32_t;    // point, owner and part indices
using BondIndex = std::int64_t;  // bond offsets (a million points have ~3e7 bonds)

constexpr int kDofsPerPoint = 6;  // u, v, w, rx, ry, rz in global axes

// DOF names in storage order, used by input (constraints) and output.
// The default horizon factor m (δ = m Δx): 28 neighbours on a square grid (seed §7).
inline constexpr double kDefaultHorizonFactor = 3.015;
inline constexpr const char* kDofNames[kDofsPerPoint] = {"ux", "uy", "uz", "rx", "ry", "rz"};

// The DOFs q[0..5] of a point at x in rigid-body motion m: the translation e_m (m < 3), or the
// rotation w = e_(m−3) / L about x0 (u = w × (x − x0), r = w). Supports' check and the
// multigrid's near null space use it.
inline void rigid_motion(const Vec3& x, const Vec3& x0, int m, double L, double* q) {
  for (int a = 0; a < kDofsPerPoint; ++a) q[a] = 0.0;
  if (m < 3) {
    q[m] = 1.0;
    return;
  }
  const Vec3 w = Vec3::Unit(m - 3) / L;
  const Vec3 u = w.cross(x - x0);
  for (int a = 0; a < 3; ++a) q[a] = u[a], q[3 + a] = w[a];
}

}  // namespace pdshell
