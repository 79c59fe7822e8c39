#include "solver/edge_loads.hpp"

#include <algorithm>
#include <cmath>

namespace pdshell {

namespace {

double add_membrane_edge_load(const StaticProblem& pb, const MembraneEdgeLoad& load,
                              std::vector<double>& f) {
  const ShellModel& model = *pb.model;
  const PointCloud& cl = model.cloud();
  const Bonds& b = model.bonds();
  const Index n_pts = cl.n_points();
  if (load.edge.empty() || !(load.length > 0.0)) return 0.0;
  // The material and thickness at the edge, and the part's surface normal there.
  const Index o0 = [&] {
    for (Index o = cl.owner_offset[load.edge[0]]; o < cl.owner_offset[load.edge[0] + 1]; ++o)
      if (cl.owner_part[o] == load.part) return o;
    return cl.owner_offset[load.edge[0]];
  }();
  const Material& mat = cl.materials[cl.owner_material[o0]];
  const double E = mat.E, nu = mat.nu, h = cl.owner_thickness[o0];
  const Vec3 nz = cl.owner_normal[o0];
  const Vec3 n = load.normal, s = nz.cross(n);
  // The uniform membrane state: N = p_n n⊗n + p_s (n⊗s + s⊗n), its plane-stress strain ε.
  const double pn = load.load.dot(n), ps = load.load.dot(s);
  const double enn = pn / (E * h), ess = -nu * pn / (E * h), ens = ps * (1.0 + nu) / (E * h);
  Eigen::Matrix3d eps = enn * n * n.transpose() + ess * s * s.transpose() +
                        ens * (n * s.transpose() + s * n.transpose());
  const Vec3 x0 = cl.x[load.edge[0]];
  std::vector<double> q(std::size_t(kDofsPerPoint) * n_pts, 0.0), f0(q.size()), f1(q.size());
  for (Index p = 0; p < n_pts; ++p) {
    const Vec3 u = eps * (cl.x[p] - x0);
    for (int a = 0; a < 3; ++a) q[std::size_t(kDofsPerPoint) * p + a] = u[a];
  }
  // As the solvers see them: mirrored layer points follow their partners, and their forces act
  // on the partners (the layer points themselves are not in the loaded strip).
  pb.internal_residual(q.data(), f1.data());
  std::fill(q.begin(), q.end(), 0.0);
  pb.internal_residual(q.data(), f0.data());  // the thermal forces alone (0 unheated)
  // The points within two horizons of the edge: two hops through the part's bonds.
  std::vector<std::uint8_t> in(n_pts, 0);
  std::vector<Index> front(load.edge.begin(), load.edge.end()), next;
  for (Index p : front) in[p] = 1;
  for (int hop = 0; hop < 2; ++hop) {
    next.clear();
    for (Index p : front)
      for (Index o = cl.owner_offset[p]; o < cl.owner_offset[p + 1]; ++o) {
        if (cl.owner_part[o] != load.part) continue;
        for (BondIndex i = b.offset[o]; i < b.offset[o + 1]; ++i) {
          const Index j = cl.owner_point[b.nbr[i]];
          if (!in[j] && !cl.fictitious[j]) in[j] = 1, next.push_back(j);
        }
      }
    front.swap(next);
  }
  Vec3 R = Vec3::Zero();
  for (Index p = 0; p < n_pts; ++p)
    if (in[p])
      for (int a = 0; a < 3; ++a)
        R[a] -= f1[std::size_t(kDofsPerPoint) * p + a] - f0[std::size_t(kDofsPerPoint) * p + a];
  const Vec3 P = load.load * load.length;
  const double scale = R.squaredNorm() > 0.0 ? R.dot(P) / R.squaredNorm() : 0.0;
  for (Index p = 0; p < n_pts; ++p)
    if (in[p])
      for (int a = 0; a < kDofsPerPoint; ++a) {
        const std::size_t i = std::size_t(kDofsPerPoint) * p + a;
        f[i] -= scale * (f1[i] - f0[i]);
      }
  return P.norm() > 0.0 ? (R - P).norm() / P.norm() : 0.0;
}

}  // namespace

double add_membrane_edge_loads(const ShellModel& model, const std::vector<MembraneEdgeLoad>& loads,
                               std::vector<double>& f_ext, std::vector<LoadChannel>* channels) {
  StaticProblem pb;  // serial, no constraints: its residual only
  pb.model = &model;
  double worst = 0.0;
  for (const auto& ml : loads)
    worst = std::max(worst, add_membrane_edge_load(
                                pb, ml, ml.channel < 0 ? f_ext : channels->at(std::size_t(ml.channel)).f_ext));
  return worst;
}

}  // namespace pdshell
