// Stress resultants per point, recovered from the bond measures (docs/model.md §13).
//
// For owner k, in its local surface frame (1 = its first tangent a1, 2 = n × a1, n = its normal),
// the strains are the least-squares fit of its intact bonds' measures (weights ξ A_j, the energy's
// bond sums without the correction weights ω, which may vanish), with (c, s) the bond direction
// t in that frame:
//   membrane   e − α T_kj ≈ ε11 c² + ε22 s² + 2 ε12 c s     (mechanical strain)
//   bending    e_b        ≈ κ11 c² + κ22 s² + 2 κ12 c s     (strain at z = ε + z κ)
// A homogeneous field gives its exact strains on any family with three bond directions, a
// truncated one included. N and M are the classical plane-stress resultants of k's material:
//   N = h C ε,  M = (h³/12) C κ,  C = E/(1 − ν²) [1 ν 0; ν 1 0; 0 0 (1 − ν)/2]
// on (·11, ·22, 2·12), so N [N/m], M [N m/m] (M_ab = ∫ σ_ab z dz, z along n).
// The transverse shear force is that of moment equilibrium, Q_a = ∂M_ab/∂x_b [N/m] (a shell
// without distributed moments), the least-squares gradient of the neighbours' M (in k's frame).
// Not ks G h γ from the bond shear γ: on a lattice with δ > h, γ's bond-averaged rotation
// carries a parasitic part ∝ δ² w''' (the one behind shear locking): 20 % of Q in a cantilever
// with δ = 1.5 h (tests/test_outputs.cpp), while ∂M/∂x follows the statics to 2 %.
// The von Mises stress of the faces z = ±h/2 (plane stress, σ = C (ε ± h κ / 2)) is vm_top
// (+n side) and vm_bottom [Pa]. A point's values are those of its first owner (its first part).
// Owners whose intact bonds do not determine the fit (fewer than three directions, e.g. fully
// damaged) get NaN.
#pragma once
#include <functional>
#include <vector>

#include "model/shell_model.hpp"

namespace pdshell {

struct Resultants {
  static constexpr int kFields = 10;
  static constexpr const char* kNames[kFields] = {"N11", "N22", "N12", "M11", "M22",
                                                  "M12", "Q1",  "Q2",  "vm_top", "vm_bottom"};
  // Point-major: values[kFields * p + f] for point p and field f (in kNames order).
  std::vector<double> values;
};

// q: the DOFs of every point of the model, ghosts expanded (and, distributed, the halo fresh).
// Values for every point; fictitious points get theirs too (the writers drop them).
// Distributed models: `exchange_halo(values, stride)` refreshes the halo points' entries of a
// point-major array from their owners (Partition::exchange_points), so that Q at an owned point
// reads its neighbours' M as their own process computed it (a halo point's family is not whole
// here); collective. Serial: nullptr.
Resultants compute_resultants(const ShellModel& model, const double* q,
                              const std::function<void(double*, int)>& exchange_halo = nullptr);

}  // namespace pdshell
