#include "geometry/surface.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/error.hpp"
#include "core/limits.hpp"

namespace pdshell {
namespace {

struct Metric {
  Vec3 x, rs, rt;
};

// Position and tangents: the exact ones where the spec has them, else central differences
// (exact enough for smooth maps: O(h²) ~ 1e-10).
Metric metric(const SurfaceSpec& sp, double s, double t) {
  Metric m;
  m.x = sp.r(s, t);
  if (sp.tangents) {
    std::tie(m.rs, m.rt) = sp.tangents(s, t);
    return m;
  }
  const double hs = 1e-5 * (sp.s1 - sp.s0), ht = 1e-5 * (sp.t1 - sp.t0);
  m.rs = (sp.r(s + hs, t) - sp.r(s - hs, t)) / (2 * hs);
  m.rt = (sp.r(s, t + ht) - sp.r(s, t - ht)) / (2 * ht);
  return m;
}

}  // namespace

Index add_surface(PointCloud& cloud, const SurfaceSpec& sp,
                  std::vector<std::pair<Index, std::vector<int>>>* fixed_dofs,
                  std::vector<Ghost>* ghosts) {
  if (sp.ns < 1 || sp.nt < 1) throw Error("geometry", "a surface needs at least 1x1 points");
  const double ds = (sp.s1 - sp.s0) / sp.ns, dt = (sp.t1 - sp.t0) / sp.nt;
  // Sizes first (a huge grid is refused before its first point is evaluated): the material grid
  // with the family size of a regular lattice, π m² bonds per point.
  auto check_size = [&](double n_points) {
    check_memory("", estimate_memory(static_cast<std::int64_t>(std::min(n_points, 9e18)),
                                     estimate_bonds(n_points, sp.horizon_factor)), SolverMemory::none, "");
  };
  check_size(double(sp.ns) * double(sp.nt));

  // Spacing: area-weighted mean over the material points of the larger physical cell side.
  double spacing = sp.spacing;
  if (spacing <= 0.0) {
    double wsum = 0.0, asum = 0.0;
    for (int j = 0; j < sp.nt; ++j)
      for (int i = 0; i < sp.ns; ++i) {
        const Metric m = metric(sp, sp.s0 + (i + 0.5) * ds, sp.t0 + (j + 0.5) * dt);
        const double a = m.rs.cross(m.rt).norm() * ds * dt;
        wsum += a * std::max(m.rs.norm() * ds, m.rt.norm() * dt);
        asum += a;
      }
    if (!(asum > 0.0)) throw Error("geometry", "the surface has zero area (degenerate map)");
    spacing = wsum / asum;
  }
  const Index part = static_cast<Index>(cloud.parts.size());
  cloud.parts.push_back(Part{sp.name, spacing, sp.horizon_factor});
  const double delta = sp.horizon_factor * spacing;

  // Layers per edge: enough parameter steps to cover δ at the edge's midpoint.
  std::array<int, 4> layers = {0, 0, 0, 0};
  std::array<const EdgeSupport*, 4> support = {nullptr, nullptr, nullptr, nullptr};
  for (const auto& es : sp.supports) {
    int e = -1;
    for (int k = 0; k < 4; ++k)
      if (sp.edge_names[k] == es.edge) e = k;
    if (e < 0) throw Error("geometry", "no edge '" + es.edge + "'");
    if ((e < 2 && sp.closed_s) || (e >= 2 && sp.closed_t))
      throw Error("geometry", "edge '" + es.edge + "' lies in a closed direction and has no layers");
    support[e] = &es;
    const double sm = e == 0 ? sp.s0 : e == 1 ? sp.s1 : 0.5 * (sp.s0 + sp.s1);
    const double tm = e == 2 ? sp.t0 : e == 3 ? sp.t1 : 0.5 * (sp.t0 + sp.t1);
    const Metric m = metric(sp, sm, tm);
    const double step = e < 2 ? m.rs.norm() * ds : m.rt.norm() * dt;
    const double n_layers = std::ceil(delta / step - 1e-9);
    if (!(n_layers < 1e9))  // the grid check below refuses it; keep the count in range
      check_size(std::max(n_layers, 1e9) * double(e < 2 ? sp.nt : sp.ns));
    layers[e] = static_cast<int>(n_layers);
  }
  check_size(double(cloud.n_points()) + (double(sp.ns) + layers[0] + layers[1]) * (double(sp.nt) + layers[2] + layers[3]));
  const int i0 = -layers[0], i1 = sp.ns + layers[1], j0 = -layers[2], j1 = sp.nt + layers[3];

  auto& all = cloud.sets[sp.name];
  auto& fict = cloud.sets[sp.name + ".fictitious"];
  std::array<std::vector<Index>*, 4> edge;
  std::array<std::vector<double>*, 4> elen;
  std::array<std::vector<Vec3>*, 4> eoff;
  for (int e = 0; e < 4; ++e) {
    const bool closed = e < 2 ? sp.closed_s : sp.closed_t;
    if (closed) {
      edge[e] = nullptr;
      elen[e] = nullptr;
      eoff[e] = nullptr;
      continue;
    }
    edge[e] = &cloud.sets[sp.name + "." + sp.edge_names[e]];
    elen[e] = &cloud.edge_lengths[sp.name + "." + sp.edge_names[e]];
    eoff[e] = &cloud.edge_offsets[sp.name + "." + sp.edge_names[e]];
  }
  std::vector<Index> grid(std::size_t(i1 - i0) * std::size_t(j1 - j0), -1);  // (i, j) -> point
  std::vector<Index> owner_of;  // point - first_point -> its owner (for the mirrored frames)
  const Index first_point = cloud.n_points();
  struct Pending {
    Index point;
    int i, j;
  };
  std::vector<Pending> mirrored;
  for (int j = j0; j < j1; ++j) {
    for (int i = i0; i < i1; ++i) {
      const bool in_s = i >= 0 && i < sp.ns, in_t = j >= 0 && j < sp.nt;
      const double s = sp.s0 + (i + 0.5) * ds, t = sp.t0 + (j + 0.5) * dt;
      const Metric m = metric(sp, s, t);
      Vec3 nrm = m.rs.cross(m.rt);
      const double area = nrm.norm() * ds * dt;
      if (!(area > 0.0))
        throw Error("geometry", "zero area at (s, t) = (" + std::to_string(s) + ", " +
                                    std::to_string(t) + "): the map is degenerate there");
      nrm /= nrm.norm();
      if (sp.flip_normal) nrm = -nrm;
      const bool real = in_s && in_t;
      const Index p = cloud.add_point(m.x, part, sp.material, area, sp.thickness, nrm, m.rs, !real);
      grid[std::size_t(j - j0) * std::size_t(i1 - i0) + std::size_t(i - i0)] = p;
      owner_of.push_back(cloud.n_owners() - 1);
      if (!real) {
        fict.push_back(p);
        const int es = i < 0 ? 0 : (i >= sp.ns ? 1 : -1), et = j < 0 ? 2 : (j >= sp.nt ? 3 : -1);
        // The support it belongs to (for reactions): beyond two edges, the s edge's.
        cloud.sets[sp.name + "." + sp.edge_names[es >= 0 ? es : et] + ".layers"].push_back(p);
        const bool any_fixed = (es >= 0 && !support[es]->mirror) || (et >= 0 && !support[et]->mirror);
        if (!any_fixed) {  // every edge it lies beyond is mirrored: resolve the partner later
          mirrored.push_back({p, i, j});
          continue;
        }
        // A corner layer point beyond a fixed edge takes the union of the fixed DOFs.
        std::vector<int> dofs;
        for (int e : {es, et})
          if (e >= 0 && !support[e]->mirror)
            dofs.insert(dofs.end(), support[e]->dofs.begin(), support[e]->dofs.end());
        std::sort(dofs.begin(), dofs.end());
        dofs.erase(std::unique(dofs.begin(), dofs.end()), dofs.end());
        if (fixed_dofs) fixed_dofs->push_back({p, dofs});
        continue;
      }
      all.push_back(p);
      const double ls = m.rs.norm() * ds, lt = m.rt.norm() * dt;  // cell sides
      // The edge rows, with the vector from the cell centre to its edge side's middle.
      auto on_edge = [&](int e, double se, double te, double l) {
        edge[e]->push_back(p), elen[e]->push_back(l);
        eoff[e]->push_back(sp.r(se, te) - m.x);
      };
      if (i == 0 && edge[0]) on_edge(0, sp.s0, t, lt);
      if (i == sp.ns - 1 && edge[1]) on_edge(1, sp.s1, t, lt);
      if (j == 0 && edge[2]) on_edge(2, s, sp.t0, ls);
      if (j == sp.nt - 1 && edge[3]) on_edge(3, s, sp.t1, ls);
    }
  }
  // Output cells: the dual quads joining the centres of neighbouring material cells, (i, j),
  // (i+1, j), (i+1, j+1), (i, j+1), counter-clockwise about the normal; across the seam of a
  // closed direction (of 3 or more points: with 2 the seam quad would repeat the other one).
  auto at = [&](int i, int j) {
    return grid[std::size_t(j - j0) * std::size_t(i1 - i0) + std::size_t(i - i0)];
  };
  const int qs = sp.closed_s && sp.ns >= 3 ? sp.ns : sp.ns - 1;
  const int qt = sp.closed_t && sp.nt >= 3 ? sp.nt : sp.nt - 1;
  for (int j = 0; j < qt; ++j)
    for (int i = 0; i < qs; ++i) {
      const int i2 = (i + 1) % sp.ns, j2 = (j + 1) % sp.nt;
      if (sp.flip_normal)
        cloud.add_cell(part, {at(i, j), at(i, j2), at(i2, j2), at(i2, j)});
      else
        cloud.add_cell(part, {at(i, j), at(i2, j), at(i2, j2), at(i, j2)});
    }
  // Mirrored layers: the partner is the material point at the mirrored grid position.
  for (const auto& g : mirrored) {
    Ghost gh;
    gh.point = g.point;
    gh.sign.fill(1.0);
    int i = g.i, j = g.j;
    auto too_few_rows = [&] {
      return Error("geometry", "a mirrored edge (a clamped edge of the default formulation, or "
                               "`supports: mirror`) needs at least as many rows as layers (" +
                                   std::to_string(std::max({layers[0], layers[1], layers[2],
                                                            layers[3]})) +
                                   "): refine the grid across it, or use fixed layers");
    };
    // A mirror image beyond the opposite edge (fewer rows than layers) has no partner; that
    // edge may also have no support to flip by.
    int flips = 0, flipped = -1;  // the edges mirrored across, and the last of them
    auto flip = [&](int e) {
      if (!support[e]) throw too_few_rows();
      for (int d : support[e]->dofs) gh.sign[d] = -gh.sign[d];
      ++flips, flipped = e;
    };
    if (i < 0) i = -1 - i, flip(0);
    if (i >= sp.ns) i = 2 * sp.ns - 1 - i, flip(1);
    if (j < 0) j = -1 - j, flip(2);
    if (j >= sp.nt) j = 2 * sp.nt - 1 - j, flip(3);
    if (i < 0 || i >= sp.ns || j < 0 || j >= sp.nt) throw too_few_rows();
    gh.partner = at(i, j);
    // The partner's frame turned into the point's, R = Σ_k e_k(point) e_k(partner)ᵀ: on a
    // curved surface the layer's normal is not the partner's.
    const Index op = owner_of[gh.partner - first_point], og = owner_of[gh.point - first_point];
    const Vec3 np = cloud.owner_normal[op], tp = cloud.owner_tangent[op];
    const Vec3 ng = cloud.owner_normal[og], tg = cloud.owner_tangent[og];
    if (np != ng || tp != tg) {
      const Vec3 fp[3] = {tp, np.cross(tp), np}, fg[3] = {tg, ng.cross(tg), ng};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          gh.rot[3 * a + b] = fg[0][a] * fp[0][b] + fg[1][a] * fp[1][b] + fg[2][a] * fp[2][b];
      gh.rotated = true;
    }
    // A clamp's image across one edge that asks for it: the normal coupling of Ghost::coupling,
    // with s = half the point–partner distance and e towards the partner.
    if (flips == 1 && support[flipped]->even_clamp_image && gh.antisymmetric()) {
      const Vec3 d = cloud.x[gh.partner] - cloud.x[gh.point];
      const Vec3 e = (d - d.dot(np) * np).normalized();
      const Vec3 c = -0.5 * d.norm() * np.cross(e);
      for (int a = 0; a < 3; ++a) gh.coupling[a] = c[a], gh.normal[a] = ng[a];
      gh.coupled = true;
    }
    if (ghosts) ghosts->push_back(gh);
  }
  return part;
}

}  // namespace pdshell
