#include "family/bonds.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/error.hpp"

namespace pdshell {
namespace {

// Uniform 3D cell list over the points of one part, cell size = horizon.
struct CellList {
  double h = 1.0;
  Vec3 lo;
  std::unordered_map<std::int64_t, std::vector<Index>> cells;

  static std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i * 2097152 + j) * 2097152 + k;
  }
  std::array<std::int64_t, 3> cell_of(const Vec3& x) const {
    return {static_cast<std::int64_t>(std::floor((x[0] - lo[0]) / h)),
            static_cast<std::int64_t>(std::floor((x[1] - lo[1]) / h)),
            static_cast<std::int64_t>(std::floor((x[2] - lo[2]) / h))};
  }
};

}  // namespace

Bonds build_bonds(const PointCloud& cloud, double join_angle_deg) {
  const Index n_own = cloud.n_owners();
  std::vector<std::vector<Index>> family(n_own);
  if (n_own == 0) return Bonds{std::vector<BondIndex>(1, 0), {}, {}, {}, {}, {}, {}, {}, {}, {}};
  double delta_max = 0.0;
  for (const auto& part : cloud.parts) {
    if (!(part.delta() > 0.0)) throw Error("part " + part.name, "horizon must be positive");
    delta_max = std::max(delta_max, part.delta());
  }
  const double join_cos = std::cos(join_angle_deg * 3.14159265358979323846 / 180.0);
  CellList grid;
  grid.h = delta_max;
  grid.lo = cloud.x[0];
  for (const auto& x : cloud.x) grid.lo = grid.lo.cwiseMin(x);
  grid.lo.array() -= delta_max;
  for (Index o = 0; o < n_own; ++o) {
    auto c = grid.cell_of(cloud.x[cloud.owner_point[o]]);
    grid.cells[CellList::key(c[0], c[1], c[2])].push_back(o);
  }
#pragma omp parallel for schedule(dynamic, 256)
  for (Index o = 0; o < n_own; ++o) {
    const Vec3& xo = cloud.x[cloud.owner_point[o]];
    const Index po = cloud.owner_part[o];
    const double d_o = cloud.parts[po].delta();
    auto c = grid.cell_of(xo);
    auto& fam = family[o];
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          auto it = grid.cells.find(CellList::key(c[0] + di, c[1] + dj, c[2] + dk));
          if (it == grid.cells.end()) continue;
          for (Index q : it->second) {
            if (cloud.owner_point[q] == cloud.owner_point[o]) continue;
            const Index pq = cloud.owner_part[q];
            double d = d_o;
            if (pq != po) {
              // Across parts only where the surfaces continue smoothly (docs/model.md §7 joins
              // meeting parts through joint points only); the larger horizon keeps families
              // symmetric.
              if (cloud.owner_normal[o].dot(cloud.owner_normal[q]) < join_cos) continue;
              d = std::max(d_o, cloud.parts[pq].delta());
            }
            if ((cloud.x[cloud.owner_point[q]] - xo).squaredNorm() <= d * d * (1.0 + 2e-9))
              fam.push_back(q);
          }
        }
    std::sort(fam.begin(), fam.end());  // deterministic order, independent of hashing
  }

  Bonds b;
  b.offset.assign(n_own + 1, 0);
  for (Index o = 0; o < n_own; ++o) b.offset[o + 1] = b.offset[o] + family[o].size();
  const BondIndex nb = b.offset[n_own];
  b.nbr.resize(nb);
  b.xi.resize(nb);
  b.inv_xi.resize(nb);
  b.t.resize(3 * nb);
  b.n.resize(3 * nb);
  b.intact.assign(nb, 1);
  b.weight.assign(nb, 1.0);
  bool degenerate = false;
#pragma omp parallel for schedule(static) reduction(|| : degenerate)
  for (Index o = 0; o < n_own; ++o) {
    const Vec3& xk = cloud.x[cloud.owner_point[o]];
    for (BondIndex i = b.offset[o]; i < b.offset[o + 1]; ++i) {
      const Index q = family[o][i - b.offset[o]];
      b.nbr[i] = q;
      const Vec3 d = cloud.x[cloud.owner_point[q]] - xk;
      b.xi[i] = d.norm();
      b.inv_xi[i] = 1.0 / b.xi[i];
      // Bond frame normal: normalised mean of the two normals (docs/model.md §6).
      Vec3 nb_vec = cloud.owner_normal[o] + cloud.owner_normal[q];
      const double nn = nb_vec.norm();
      Vec3 tv = d - d.dot(nb_vec / std::max(nn, 1e-300)) * (nb_vec / std::max(nn, 1e-300));
      const double tn = tv.norm();
      if (nn < 1e-8 || tn < 1e-12 * b.xi[i]) {
        degenerate = true;
        continue;
      }
      nb_vec /= nn;
      tv /= tn;
      for (int c = 0; c < 3; ++c) {
        b.n[3 * i + c] = nb_vec[c];
        b.t[3 * i + c] = tv[c];
      }
    }
  }
  if (degenerate)
    throw Error("geometry",
                "a bond is (nearly) parallel to the surface normal or joins opposite normals; "
                "check the surface orientation and spacing");
  return b;
}

}  // namespace pdshell
