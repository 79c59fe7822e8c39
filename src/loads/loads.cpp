#include "loads/loads.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace pdshell {

namespace {

using ForceFn = std::function<void(Index, const Vec3&, const Vec3&)>;

// An entry's own history (quasi-static runs): a load channel with its own load factor.
LoadChannel* open_channel(LoadTargets& t, const Where& where, const History& history) {
  LoadChannel c;
  c.where = where.at("history");
  c.history = history;
  c.f_ext.assign(t.f_ext.size(), 0.0);
  c.prescribed.assign(t.f_ext.size(), 0.0);
  t.channels.push_back(std::move(c));
  return &t.channels.back();
}

// Seed §7.7, Eq. 63–67: the pressure of a fluid that fills a closed shell and decelerates
// with it. Fluid acceleration a (m/s², e.g. upward when a falling egg is stopped), up = a/|a|.
// A selected point k whose outward normal n_k faces away from a (c_k = n_k·up < 0) carries
// the fluid column between it and the shell's opposite side along up, of height H_k:
//   F_z = ρ V_k |a| with V_k = (A_k |c_k|) H_k (the column over the projection of A_k),
//   F_n = F_z / |c_k| along n_k, p_k = F_n / A_k = ρ |a| H_k.
// H_k: the selected point j on the far side (c_j > 0) nearest to the line x_k + s·up (s > 0),
// refined to where that line meets j's tangent plane. Other points get nothing.
void fluid_inertia(const Selector& sel, const PointCloud& cloud, const LoadSpec& load,
                   const ForceFn& add_force) {
  const Where& w = load.where;
  const double rho = load.value;  // [kg/m³]
  const Vec3 a = load.vector;     // [m/s²]
  const Vec3 up = a.normalized();
  const std::vector<Index> pts = sel.select(load.selection);
  std::vector<Vec3> normal(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    Vec3 nsum = Vec3::Zero();
    for (Index o = cloud.owner_offset[pts[i]]; o < cloud.owner_offset[pts[i] + 1]; ++o)
      nsum += cloud.owner_area[o] * cloud.owner_normal[o];
    normal[i] = nsum.normalized();
  }
  std::vector<Index> far;  // far-side points, in selection order
  std::vector<Vec3> far_n;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (normal[i].dot(up) > 0.0) far.push_back(pts[i]), far_n.push_back(normal[i]);
  // The far points on a grid in the plane normal to up: a loaded point's nearest line
  // neighbour is searched ring by ring around its cell (not over all far points).
  const Vec3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  auto plane = [&](const Vec3& x) { return std::array<double, 2>{x.dot(e1), x.dot(e2)}; };
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (Index p : far) {
    const auto u = plane(cloud.x[p]);
    for (int d = 0; d < 2; ++d) lo[d] = std::min(lo[d], u[d]), hi[d] = std::max(hi[d], u[d]);
  }
  const double extent = far.empty() ? 0.0 : std::max(hi[0] - lo[0], hi[1] - lo[1]);
  const double cell = extent > 0.0 ? extent / std::max(1.0, std::sqrt(double(far.size()))) : 1.0;
  const std::string closed_msg =
      "no selected point lies beyond a loaded point along the acceleration: fluid_inertia "
      "needs a closed surface with outward normals";
  if (far.empty()) {  // an open surface (a bowl opening along up), or inward normals
    bool any_loaded = false;
    for (const Vec3& nk : normal) any_loaded = any_loaded || nk.dot(up) < 0.0;
    w.fail("acceleration", any_loaded ? closed_msg
                                      : "no selected point has its outward normal against "
                                        "the acceleration (is the normal outward?)");
  }
  auto cell_of = [&](const std::array<double, 2>& u) {  // clamped: a far-off point stays in range
    auto idx = [&](int d) {
      return std::int64_t(std::clamp(std::floor((u[d] - lo[d]) / cell), -1e15, 1e15));
    };
    return std::array<std::int64_t, 2>{idx(0), idx(1)};
  };
  const std::int64_t n_cells = far.empty() ? 0 : cell_of({hi[0], hi[1]})[0] + 1;
  const std::int64_t n_cells_y = far.empty() ? 0 : cell_of({hi[0], hi[1]})[1] + 1;
  std::vector<std::vector<std::uint32_t>> grid(n_cells * n_cells_y);
  for (std::size_t i = 0; i < far.size(); ++i) {
    const auto g = cell_of(plane(cloud.x[far[i]]));
    grid[g[0] * n_cells_y + g[1]].push_back(static_cast<std::uint32_t>(i));
  }
  std::size_t n_loaded = 0;
  for (std::size_t ik = 0; ik < pts.size(); ++ik) {
    const Index k = pts[ik];
    const Vec3& nk = normal[ik];
    const double ck = nk.dot(up);
    if (!(ck < 0.0)) continue;
    const Vec3& xk = cloud.x[k];
    // Nearest to the line x_k + s·up (s > 0); ties to the first in selection order.
    double best = std::numeric_limits<double>::max();
    std::size_t best_i = far.size();
    const auto gk = cell_of(plane(xk));
    const std::int64_t r_max = std::max(n_cells, n_cells_y) + std::abs(gk[0]) + std::abs(gk[1]);
    for (std::int64_t r = 0; r <= r_max; ++r) {
      for (std::int64_t gx = gk[0] - r; gx <= gk[0] + r; ++gx)
        for (std::int64_t gy = gk[1] - r; gy <= gk[1] + r; ++gy) {
          if (std::max(std::abs(gx - gk[0]), std::abs(gy - gk[1])) != r) continue;  // ring
          if (gx < 0 || gy < 0 || gx >= n_cells || gy >= n_cells_y) continue;
          for (std::uint32_t i : grid[gx * n_cells_y + gy]) {
            const Vec3 d = cloud.x[far[i]] - xk;
            const double s_along = d.dot(up);
            if (!(s_along > 0.0)) continue;
            const double perp = (d - s_along * up).squaredNorm();
            if (perp < best || (perp == best && i < best_i)) best = perp, best_i = i;
          }
        }
      // Points of later rings lie at least r cells away in the plane.
      const double reach = r * cell;
      if (best_i < far.size() && best < reach * reach * (1.0 - 1e-12)) break;
    }
    double H = -1.0;
    if (best_i < far.size()) {
      const Vec3 d = cloud.x[far[best_i]] - xk;
      const double s_along = d.dot(up);
      const double cn = far_n[best_i].dot(up);
      H = cn > 0.2 ? far_n[best_i].dot(d) / cn : s_along;  // tangent-plane intersection
      if (!(H > 0.0)) H = s_along;
    }
    if (H < 0.0) w.fail("acceleration", closed_msg);
    const double p = rho * a.norm() * H;  // [Pa]
    for (Index o = cloud.owner_offset[k]; o < cloud.owner_offset[k + 1]; ++o)
      add_force(k, p * cloud.owner_area[o] * cloud.owner_normal[o], Vec3::Zero());
    ++n_loaded;
  }
  if (n_loaded == 0)
    w.fail("acceleration", "no selected point has its outward normal against the "
                           "acceleration (is the normal outward?)");
}


}  // namespace

void apply_load(const Selector& sel, LoadTargets& t, const LoadSpec& load) {
  const PointCloud& cloud = t.cloud;
  LoadChannel* ch = load.has_history ? open_channel(t, load.where, load.history) : nullptr;
  std::vector<double>& target = ch ? ch->f_ext : t.f_ext;
  auto add_force = [&](Index p, const Vec3& f, const Vec3& mom) {
    for (int a = 0; a < 3; ++a) {
      target[kDofsPerPoint * p + a] += f[a];
      target[kDofsPerPoint * p + 3 + a] += mom[a];
    }
  };
  const Where& w = load.where;
  switch (load.kind) {
    case LoadSpec::Kind::edge_load: {
      const auto& pts = sel.find_set(w, "edge", load.edge, true);
      const std::string name = sel.resolved_set_name(load.edge);
      const auto& len = cloud.edge_lengths.at(name);
      const Vec3 p = load.vector;
      const auto off = cloud.edge_offsets.find(name);
      const Index part = pts.empty() ? -1 : cloud.owner_part[cloud.owner_offset[pts[0]]];
      bool flat = load.in_plane_consistent && off != cloud.edge_offsets.end() && part >= 0;
      Vec3 nz = Vec3::Zero();
      for (Index o = 0; flat && o < cloud.n_owners(); ++o) {
        if (cloud.owner_part[o] != part) continue;
        if (nz == Vec3::Zero()) nz = cloud.owner_normal[o];
        flat = (cloud.owner_normal[o] - nz).norm() <= 1e-12;
      }
      // The edge's outward normal from its first point's offset to the edge line (a row on the
      // edge itself has none: then the row carries the load).
      const Vec3 off0 = flat && !off->second.empty() ? off->second[0] : Vec3::Zero();
      const Vec3 n_edge = off0 - off0.dot(nz) * nz;
      flat = flat && n_edge.norm() > 0.0;
      Vec3 p_in = Vec3::Zero();
      if (flat) {
        p_in = p - p.dot(nz) * nz;
        MembraneEdgeLoad ml;
        ml.edge = pts;
        ml.part = part;
        ml.load = p_in;
        ml.normal = n_edge.normalized();
        for (double l : len) ml.length += l;
        ml.channel = ch ? static_cast<int>(t.channels.size()) - 1 : -1;
        if (p_in.norm() > 0.0) t.membrane_edge_loads.push_back(std::move(ml));
      }
      const Vec3 pr = flat ? Vec3(p.dot(nz) * nz) : p;  // what the edge row carries
      for (std::size_t i = 0; i < pts.size(); ++i) {
        Vec3 mom = Vec3::Zero();
        if (load.acts_at_edge && off != cloud.edge_offsets.end()) {
          const Index o = cloud.owner_offset[pts[i]];
          const Vec3& nrm = cloud.owner_normal[o];
          mom = off->second[i].cross(pr * len[i]);
          mom -= mom.dot(nrm) * nrm;
        }
        add_force(pts[i], pr * len[i], mom);
      }
      break;
    }
    case LoadSpec::Kind::pressure: {
      // A pressure acts on the surface of the part it is given for: at a joint point only that
      // part's owner is loaded (the other parts' owners there are other surfaces).
      const Index only = sel.part_of_selection(load.selection);
      for (Index p : sel.select(load.selection))
        for (Index o = cloud.owner_offset[p]; o < cloud.owner_offset[p + 1]; ++o)
          if (only < 0 || cloud.owner_part[o] == only)
            add_force(p, load.value * cloud.owner_area[o] * cloud.owner_normal[o], Vec3::Zero());
      break;
    }
    case LoadSpec::Kind::body_force:
      for (Index p : sel.select(load.selection))
        for (Index o = cloud.owner_offset[p]; o < cloud.owner_offset[p + 1]; ++o)
          add_force(p, load.vector * cloud.owner_area[o], Vec3::Zero());
      break;
    case LoadSpec::Kind::gravity:  // force ρ A h g per owner
      for (Index p : sel.select(load.selection))
        for (Index o = cloud.owner_offset[p]; o < cloud.owner_offset[p + 1]; ++o) {
          const double rho = cloud.materials[cloud.owner_material[o]].rho;
          if (!(rho > 0.0)) w.fail("acceleration", "gravity needs a positive material density rho");
          add_force(p, rho * cloud.owner_area[o] * cloud.owner_thickness[o] * load.vector,
                    Vec3::Zero());
        }
      break;
    case LoadSpec::Kind::fluid_inertia:
      fluid_inertia(sel, cloud, load, add_force);
      break;
    case LoadSpec::Kind::point_force: {
      const auto pts = sel.select(load.selection);
      for (Index p : pts) add_force(p, load.vector / pts.size(), load.moment / pts.size());
      break;
    }
  }
}

void apply_constraint(const Selector& sel, LoadTargets& t, const ConstraintSpec& cs) {
  const std::vector<Index> pts = sel.select(cs.selection);
  const int group = static_cast<int>(t.support_names.size());
  t.support_names.push_back(cs.where.path);
  // A DOF's reaction goes to the first entry that fixes it: `{set: all, dofs: [uz, rx, ry]}`
  // claims only those DOFs, and a later support's ux, uy of the same points stay its own.
  for (Index p : pts)
    for (int id : cs.dofs)
      if (t.support_of[kDofsPerPoint * p + id] < 0) t.support_of[kDofsPerPoint * p + id] = group;
  LoadChannel* ch = cs.has_history ? open_channel(t, cs.where, cs.history) : nullptr;
  for (Index p : pts)
    for (int id : cs.dofs) {
      const std::int64_t d = kDofsPerPoint * p + id;
      t.fixed[d] = 1;
      t.prescribed[d] = ch ? 0.0 : cs.value;
      for (auto& other : t.channels) other.prescribed[d] = 0.0;  // the last entry wins
      if (ch) ch->prescribed[d] = cs.value;
    }
}

// A region overrides the thickness (or scales it) and/or the material of the owners of the
// selected points, optionally only those of one part: grooves, notches, stiffer patches.
// breakable: false — a no-fail zone (around point loads and supports, where a lattice
// concentrates strain): the owners get a copy of their material without Gc. A bond breaks only
// if one of its ends can, so bonds inside the zone never break.
void apply_region(const Selector& sel, PointCloud& cloud, RegionSpec& rs) {
  const std::vector<Index> pts = sel.select(rs.selection);
  const Index part = sel.part_key(rs.selection);
  auto no_fail_copy = [&](Index id) {
    const std::string name = cloud.materials[id].name + " (no fail)";
    for (std::size_t i = 0; i < cloud.materials.size(); ++i)
      if (cloud.materials[i].name == name) return static_cast<Index>(i);
    Material copy = cloud.materials[id];
    copy.name = name;
    copy.Gc = 0.0;
    cloud.materials.push_back(copy);
    return static_cast<Index>(cloud.materials.size() - 1);
  };
  for (Index p : pts) {
    const double hp = rs.has_thickness ? rs.thickness.draw() : 0.0;  // one draw per point
    for (Index o = cloud.owner_offset[p]; o < cloud.owner_offset[p + 1]; ++o) {
      if (part >= 0 && cloud.owner_part[o] != part) continue;
      if (rs.has_thickness) cloud.owner_thickness[o] = hp;
      cloud.owner_thickness[o] *= rs.thickness_factor;
      if (rs.material >= 0) cloud.owner_material[o] = rs.material;
      if (rs.no_fail) cloud.owner_material[o] = no_fail_copy(cloud.owner_material[o]);
    }
  }
}

std::vector<TemperatureLoad> resolve_temperatures(const Selector& sel, const PointCloud& cloud,
                                                  const std::vector<TemperatureSpec>& specs) {
  std::vector<TemperatureLoad> loads;
  const Index np = cloud.n_points();
  for (const TemperatureSpec& s : specs) {
    TemperatureLoad l;
    l.dT.assign(np, 0.0);
    std::vector<Index> pts;
    if (s.selected) {
      pts = sel.select(s.selection);
    } else {
      pts.resize(np);
      for (Index p = 0; p < np; ++p) pts[p] = p;  // fictitious points too: their bonds see T
    }
    if (s.has_value) {
      for (Index p : pts) l.dT[p] = s.value;
    } else {
      const std::vector<double> v = sel.expression_at(s.where, "expression", s.expression, pts);
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (!std::isfinite(v[i])) s.where.fail("expression", "is not finite at a point");
        l.dT[pts[i]] = v[i];
      }
    }
    l.history = s.history;
    l.step = s.step;
    loads.push_back(std::move(l));
  }
  return loads;
}

void apply_initial_velocity(const Selector& sel, const std::vector<VelocitySpec>& specs,
                            std::vector<double>& v) {
  for (const VelocitySpec& s : specs)
    for (Index p : sel.select(s.selection))
      for (int a = 0; a < 3; ++a) {
        v[kDofsPerPoint * p + a] = s.velocity[a];
        v[kDofsPerPoint * p + 3 + a] = s.angular[a];
      }
}

}  // namespace pdshell
