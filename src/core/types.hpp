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

}  // namespace pdshell
