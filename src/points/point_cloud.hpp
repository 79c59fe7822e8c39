// Material points of a shell structure: positions, per-part memberships ("owners"), named sets.
//
// A structure is a list of parts. Every point belongs to at least one part; a joint point belongs
// to several. Each (point, part) membership is an *owner*: it carries the area, thickness, material
// and frame the point has in that part, and owns a family of bonds and a dilatation (docs/model.md §7).
// Owners are stored sorted by point, so the owners of point p are owner_offset[p]..[p+1].
// Parts made from a grid or a mesh also carry surface cells between their material points, for
// output only (result.vtu renders them as a surface); the model does not use them.
#pragma once
#include <array>
#include <map>
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace pdshell {

struct Material {
  std::string name;
  double E = 0.0;        // Young's modulus [Pa]
  double nu = 0.0;       // Poisson's ratio [-]
  double alpha = 0.0;    // thermal expansion coefficient [1/K]
  double rho = 0.0;      // density [kg/m^3]
  double ks = 5.0 / 6.0; // transverse shear correction factor [-]
  double Gc = 0.0;       // critical energy release rate [J/m^2] (0: no damage)
};

struct Part {
  std::string name;
  double spacing = 0.0;          // grid spacing dx [m]
  double horizon_factor = kDefaultHorizonFactor;  // m in delta = m dx
  double delta() const { return horizon_factor * spacing; }
};

// A layer point whose DOFs follow a material point (mirrored layers): q_point = T q_partner with
// T = diag(R, R) diag(sign): the signs act on the partner's components, and R (row-major) turns
// the partner's surface frame into the point's, so that on a curved surface a mirrored
// component keeps its meaning (normal stays normal). R is the identity (rotated false) where the
// two frames are the same, e.g. on a plate and across a cylinder's end.
struct Ghost {
  Index point = -1, partner = -1;
  std::array<double, 6> sign{};
  std::array<double, 9> rot{1, 0, 0, 0, 1, 0, 0, 0, 1};
  bool rotated = false;
  // A clamp's image (every DOF antisymmetric) also moves the point along its normal by
  // coupling·r_partner (global axes): w_g = −w_p − s ψ_p, s the partner's distance from the edge
  // and ψ_p = r_p·(n_p × e) the partner's fibre slope towards the edge's inside (e): the image
  // of a clamped Kirchhoff field w = a s² is then its even continuation a s², whose shear
  // vanishes, instead of −a s², whose shear 2 w' stiffens thin shells near the clamp. Zero
  // elsewhere.
  std::array<double, 3> coupling{};
  std::array<double, 3> normal{};  // the point's normal, with coupling
  bool coupled = false;

  // Every DOF antisymmetric: a clamp's image.
  bool antisymmetric() const {
    for (double s : sign)
      if (s != -1.0) return false;
    return true;
  }

  // q_point from q_partner (6 values each).
  void expand(const double* qp, double* qg) const {
    for (int b = 0; b < 6; b += 3) {
      const double s[3] = {sign[b] * qp[b], sign[b + 1] * qp[b + 1], sign[b + 2] * qp[b + 2]};
      if (!rotated) {
        for (int a = 0; a < 3; ++a) qg[b + a] = s[a];
        continue;
      }
      for (int a = 0; a < 3; ++a)
        qg[b + a] = rot[3 * a] * s[0] + rot[3 * a + 1] * s[1] + rot[3 * a + 2] * s[2];
    }
    if (coupled) {
      const double w = coupling[0] * qp[3] + coupling[1] * qp[4] + coupling[2] * qp[5];
      for (int a = 0; a < 3; ++a) qg[a] += normal[a] * w;
    }
  }
  // fp += Tᵀ fg: the point's force acting on its partner's DOFs (the chain rule of expand).
  void fold(const double* fg, double* fp) const {
    for (int b = 0; b < 6; b += 3)
      for (int a = 0; a < 3; ++a) {
        const double t = rotated ? rot[a] * fg[b] + rot[3 + a] * fg[b + 1] + rot[6 + a] * fg[b + 2]
                                 : fg[b + a];
        fp[b + a] += sign[b + a] * t;
      }
    if (coupled) {
      const double fn = normal[0] * fg[0] + normal[1] * fg[1] + normal[2] * fg[2];
      for (int a = 0; a < 3; ++a) fp[3 + a] += coupling[a] * fn;
    }
  }
  // T[c][d] (c: the point's DOF, d: the partner's).
  double T(int c, int d) const {
    if (c / 3 != d / 3) return coupled && c < 3 ? normal[c] * coupling[d - 3] : 0.0;
    const double r = rotated ? rot[3 * (c % 3) + d % 3] : (c == d ? 1.0 : 0.0);
    return r * sign[d];
  }
};

// Sets every ghost's DOFs of q (6 per point) from its partner's.
inline void expand_ghosts(const std::vector<Ghost>& ghosts, double* q) {
  for (const auto& g : ghosts)
    g.expand(q + std::int64_t{kDofsPerPoint} * g.partner, q + std::int64_t{kDofsPerPoint} * g.point);
}

struct PointCloud {
  // Per point.
  std::vector<Vec3> x;              // reference position [m]
  std::vector<std::uint8_t> fictitious;  // 1: boundary-layer point (not a material point of output)
  std::vector<double> temperature;  // temperature change dT [K]

  // Per owner (point, part).
  std::vector<Index> owner_point;
  std::vector<Index> owner_part;
  std::vector<Index> owner_material;
  std::vector<double> owner_area;       // [m^2]
  std::vector<double> owner_thickness;  // [m]
  std::vector<Vec3> owner_normal;       // unit normal of the part's surface at the point
  std::vector<Vec3> owner_tangent;      // first unit tangent (second = normal x tangent)
  std::vector<Index> owner_offset;      // point -> owners (size n_points + 1), built by finalize()

  // Mirrored layer points (DOFs follow a partner; their own energy is not part of U).
  std::vector<Ghost> ghosts;

  std::vector<Part> parts;
  std::vector<Material> materials;

  // Output cells: VTK triangles (5) and quads (9) joining material points of one part. Cell c is
  // cell_points[cell_offset[c]..cell_offset[c+1]) in part cell_part[c]. Parts without cells
  // (element-centred meshes) have none; their points are written as vertices.
  std::vector<std::uint8_t> cell_type;
  std::vector<Index> cell_part;
  std::vector<Index> cell_offset{0};  // size n_cells + 1
  std::vector<Index> cell_points;

  // Named point sets (edges, physical groups, user selections). Keys like "right" or "plate.right".
  std::map<std::string, std::vector<Index>> sets;
  // For edge sets: the edge length each point stands for [m] (line loads), aligned with sets.
  std::map<std::string, std::vector<double>> edge_lengths;
  // For edge sets whose points lie inside the edge (cell or element centres): the vector from
  // each point to the middle of the edge piece it stands for [m, global], aligned with sets; an
  // edge_load acts there (docs/input.md `acts_at`). Absent: the points lie on the edge.
  std::map<std::string, std::vector<Vec3>> edge_offsets;

  Index n_points() const { return static_cast<Index>(x.size()); }
  Index n_owners() const { return static_cast<Index>(owner_point.size()); }
  Index n_cells() const { return static_cast<Index>(cell_type.size()); }

  // Adds a point with one owner; returns the point index.
  Index add_point(const Vec3& pos, Index part, Index material, double area, double thickness,
                  const Vec3& normal, const Vec3& tangent, bool is_fictitious);

  // Adds an output cell of 3 (triangle) or 4 (quad) points.
  void add_cell(Index part, const std::vector<Index>& pts);

  // Renumbers the cells' points (old point -> new point); drops a cell two of whose points
  // became one (a merge).
  void map_cells(const std::vector<Index>& new_point);

  // Sorts owners by point and builds owner_offset. Call after all points are added.
  void finalize();
};

}  // namespace pdshell
