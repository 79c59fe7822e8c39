// Reproducible random numbers: std::mt19937_64 (its output is fixed by the standard for a given
// seed) with hand-written transforms, since std::uniform_real_distribution and
// std::normal_distribution differ between standard libraries.
//   uniform01: u = (x >> 11) · 2⁻⁵³, in [0, 1)
//   normal:    Box–Muller, z = √(−2 ln(1 − u1)) cos(2π u2), one value per two draws
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

namespace pdshell {

inline double uniform01(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

inline double standard_normal(std::mt19937_64& g) {
  const double u1 = uniform01(g), u2 = uniform01(g);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

}  // namespace pdshell
