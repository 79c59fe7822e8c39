// Linear stiffness of the bond terms, assembled row-wise from the same constants as the kernel.
//
// K_bond is the Hessian of the bond-sum energies (membrane stretch, bending stretch, transverse
// shear, drilling) — everything except the two dilatation terms a1 θ² and ab θb², which couple
// second neighbours and are left to the matrix-free kernel. With `symmetric_drilling` the full
// drilling energy's Hessian is used (SPD: a preconditioner), and with the shear correction
// (ModelOptions::shear_correction, which the bond terms do not contain) the shear is softened;
// otherwise the drilling rows follow the kernel exactly (rotations only, unsymmetric).
#pragma once
#include <Eigen/SparseCore>
#include <vector>

#include "model/shell_model.hpp"

namespace pdshell {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, std::int64_t>;

// dof_map: global dof -> row/column index in the result, or −1 to drop (fixed DOF).
// keep_radius > 0: a sparsified operator for preconditioning — only bonds with ξ ≤ keep_radius·Δx,
// each owner's kept bonds scaled to carry the full family's Σ ξ V_j.
SparseMatrix assemble_bond_stiffness(const ShellModel& model, const std::vector<std::int64_t>& dof_map,
                                     std::int64_t n_rows, bool symmetric_drilling,
                                     double keep_radius = 0.0,
                                     const std::vector<Ghost>* ghosts = nullptr);
// With ghosts (mirrored layer points, q_g = sign ∘ q_partner) the result is Tᵀ K T: ghost rows
// and columns are folded onto their partners.

// Gershgorin bound Σ_j |K_ij| of the full linear stiffness (bond terms + dilatation terms) for
// every DOF, without storing K: the ADR stable-mass bound of docs/model.md §9.
std::vector<double> stiffness_row_abs_sums(const ShellModel& model);

}  // namespace pdshell
