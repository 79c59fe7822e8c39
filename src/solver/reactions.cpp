#include "solver/reactions.hpp"

#include <algorithm>
#include <cmath>

namespace pdshell {
namespace {

// Adds a nodal force/moment f (6 values) at x to r (force, moment about the origin).
void add_at(const Vec3& x, const double* f, double* r) {
  const Vec3 F(f[0], f[1], f[2]);
  const Vec3 M = x.cross(F);
  for (int a = 0; a < 3; ++a) r[a] += F[a], r[3 + a] += M[a] + f[3 + a];
}

}  // namespace

std::vector<Reaction> compute_reactions(const StaticProblem& pb, const double* q,
                                        double load_factor) {
  std::vector<double> f(pb.n_dofs(), 0.0);
  // The variational forces (ShellModel::internal_forces_for_reactions): a non-variational
  // drilling penalty's moments on fixed or mirrored rotations are balanced by no force
  // (docs/model.md §4) and are no load a support carries.
  pb.model->internal_forces_for_reactions(q, f.data());
  return reactions_from_forces(pb, f, load_factor);
}

std::vector<Reaction> reactions_from_forces(const StaticProblem& pb, const std::vector<double>& f,
                                            double load_factor) {
  const PointCloud& cl = pb.model->cloud();
  std::vector<double> folded = f;
  std::vector<std::uint8_t> is_ghost(cl.n_points(), 0);
  for (const auto& g : pb.ghosts()) {
    is_ghost[g.point] = 1;
    g.fold(&f[std::size_t(kDofsPerPoint) * g.point], &folded[std::size_t(kDofsPerPoint) * g.partner]);
  }
  const int n_groups = static_cast<int>(pb.support_names.size());
  std::vector<double> sums(6 * std::size_t(n_groups + 1), 0.0);  // the last: "other"
  auto group_of = [&](std::int64_t dof) {
    const int k = dof < static_cast<std::int64_t>(pb.support_of.size()) ? pb.support_of[dof] : -1;
    return k >= 0 && k < n_groups ? k : n_groups;
  };
  const Index n_owned = pb.n_owned_points();
  for (Index p = 0; p < n_owned; ++p) {
    if (is_ghost[p]) continue;
    // Each fixed DOF's reaction goes to its own support (a point's DOFs may have several).
    for (int a = 0; a < kDofsPerPoint; ++a) {
      const std::int64_t i = std::int64_t{kDofsPerPoint} * p + a;
      if (!pb.fixed[i]) continue;
      double r[6] = {0, 0, 0, 0, 0, 0};
      r[a] = -(folded[i] + load_factor * pb.f_ext[i]);
      add_at(cl.x[p], r, &sums[6 * std::size_t(group_of(i))]);
    }
  }
  for (const auto& g : pb.ghosts()) {
    if (g.point >= n_owned) continue;
    double* s = &sums[6 * std::size_t(group_of(std::int64_t{kDofsPerPoint} * g.point))];
    double at_g[6], at_p[6] = {0, 0, 0, 0, 0, 0};
    for (int a = 0; a < kDofsPerPoint; ++a) at_g[a] = -f[kDofsPerPoint * g.point + a];
    g.fold(&f[std::size_t(kDofsPerPoint) * g.point], at_p);
    add_at(cl.x[g.point], at_g, s);
    add_at(cl.x[g.partner], at_p, s);
  }
  // "other" is listed where the constraints leave DOFs outside the groups (not where their
  // reaction happens to vanish), so that every call lists the same supports.
  double other = 0.0;
  for (std::int64_t i = 0; i < std::int64_t{kDofsPerPoint} * n_owned; ++i)
    if (group_of(i) == n_groups) other += pb.fixed[i];
  sums.push_back(other);
  pb.sum(sums.data(), static_cast<int>(sums.size()));
  std::vector<Reaction> out;
  for (int k = 0; k <= n_groups; ++k) {
    const double* s = &sums[6 * std::size_t(k)];
    if (k == n_groups && sums.back() == 0.0) break;
    Reaction r;
    r.name = k < n_groups ? pb.support_names[k] : "other";
    for (int a = 0; a < 3; ++a) r.force[a] = s[a], r.moment[a] = s[3 + a];
    out.push_back(r);
  }
  return out;
}

Reaction applied_loads(const StaticProblem& pb, double load_factor) {
  const PointCloud& cl = pb.model->cloud();
  double s[6] = {0, 0, 0, 0, 0, 0};
  for (Index p = 0; p < pb.n_owned_points(); ++p) {
    double f[6];
    for (int a = 0; a < kDofsPerPoint; ++a)
      f[a] = load_factor * pb.f_ext[std::int64_t{kDofsPerPoint} * p + a];
    add_at(cl.x[p], f, s);
  }
  pb.sum(s, 6);
  Reaction r;
  r.name = "applied";
  for (int a = 0; a < 3; ++a) r.force[a] = s[a], r.moment[a] = s[3 + a];
  return r;
}

}  // namespace pdshell
