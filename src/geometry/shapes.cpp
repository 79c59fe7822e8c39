#include "geometry/shapes.hpp"

#include <muParser.h>

#include <memory>

#include <algorithm>
#include <cmath>
#include <utility>

namespace pdshell {
void plate_surface(const PlateShape& p, SurfaceSpec& sp) {
  const double L = p.length, W = p.width;
  const Vec3 o = p.origin;
  const Vec3 e1 = p.axis1.normalized(), e2 = (p.axis2 - p.axis2.dot(e1) * e1).normalized();
  sp.r = [o, e1, e2](double s, double t) { return Vec3(o + s * e1 + t * e2); };
  sp.tangents = [e1, e2](double, double) { return std::pair<Vec3, Vec3>(e1, e2); };
  sp.s0 = 0.0, sp.t0 = 0.0, sp.s1 = L, sp.t1 = W, sp.ns = p.nx, sp.nt = p.ny;
  // An edge row: the grid shifts by half a cell toward that edge.
  const double hs = 0.5 * L / p.nx * p.row_s;
  const double ht = 0.5 * W / p.ny * p.row_t;
  sp.s0 -= hs, sp.s1 -= hs, sp.t0 -= ht, sp.t1 -= ht;
  sp.edge_names = {"left", "right", "bottom", "top"};
  sp.spacing = std::max(L / p.nx, W / p.ny);
}

void cylinder_panel_surface(const CylinderPanelShape& c, SurfaceSpec& sp) {
  const double a0 = c.angle0 * kDegree, a1 = c.angle1 * kDegree, R = c.radius;
  const Vec3 o = c.origin;
  const Vec3 ax = c.axis.normalized();
  Vec3 ref = c.reference;
  ref = ref - ref.dot(ax) * ax;
  ref.normalize();
  const Vec3 third = ax.cross(ref);
  sp.r = [o, ax, ref, third, R](double s, double t) {
    return Vec3(o + s * ax + R * (std::cos(t) * ref + std::sin(t) * third));
  };
  sp.s0 = 0.0, sp.s1 = c.length, sp.t0 = a0, sp.t1 = a1, sp.ns = c.n_axial, sp.nt = c.n_hoop;
  sp.closed_t = std::abs(c.angle1 - c.angle0 - 360.0) < 1e-9;
  sp.edge_names = {"axial_min", "axial_max", "angle_min", "angle_max"};
  sp.flip_normal = c.outward;  // r_axial x r_angle points inward
}

std::function<Vec3(double, double)> expression_map(const std::array<std::string, 3>& expressions,
                                                   const std::string& vs, const std::string& vt) {
  struct Exprs {
    double s = 0, t = 0;
    mu::Parser p[3];
  };
  auto ex = std::make_shared<Exprs>();
  for (int c = 0; c < 3; ++c) {
    try {
      ex->p[c].DefineVar(vs, &ex->s);
      ex->p[c].DefineVar(vt, &ex->t);
      ex->p[c].DefineConst("pi", 3.14159265358979323846);
      ex->p[c].SetExpr(expressions[c]);
      ex->p[c].Eval();
    } catch (const mu::Parser::exception_type& err) {
      throw ExpressionError(c, err.GetMsg());
    }
  }
  return [ex](double s, double t) {
    ex->s = s;
    ex->t = t;
    return Vec3(ex->p[0].Eval(), ex->p[1].Eval(), ex->p[2].Eval());
  };
}

void revolution_surface(const RevolutionShape& v, SurfaceSpec& sp) {
  sp.r = [prof = expression_map({v.r, v.z, v.r}, "t", "unused")](double phi, double t) {
    const Vec3 rz = prof(t, 0.0);
    return Vec3(rz[0] * std::cos(phi), rz[0] * std::sin(phi), rz[1]);
  };
  sp.s0 = v.phi0 * kDegree, sp.s1 = v.phi1 * kDegree, sp.t0 = v.t0, sp.t1 = v.t1;
  sp.ns = v.n_phi, sp.nt = v.n_t;
  sp.closed_s = std::abs(v.phi1 - v.phi0 - 360.0) < 1e-9;
  sp.edge_names = {"phi_min", "phi_max", "t_min", "t_max"};
  sp.flip_normal = v.flip_normal;
}

void parametric_surface(const ParametricShape& m, SurfaceSpec& sp) {
  sp.r = expression_map(m.xyz, "s", "t");
  sp.s0 = m.s0, sp.s1 = m.s1, sp.t0 = m.t0, sp.t1 = m.t1;
  sp.ns = m.ns, sp.nt = m.nt;
  sp.closed_s = m.closed_s, sp.closed_t = m.closed_t;
  sp.flip_normal = m.flip_normal;
}

}  // namespace pdshell
