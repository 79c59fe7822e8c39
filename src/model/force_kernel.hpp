// The inner loops of ShellModel's two force phases (docs/model.md §3–4; the global-axes bond measures
// are in shell_model.hpp), as pure functions over ranges of owners / points.
//
// Phase 1, owner k:  θ_k  = d_k h_k Σ_j μ (e − α_k T_kj) A_j + 2 α_k T_k
//                    θb_k = d_k h_k Σ_j μ e_b A_j
// Phase 2, point P, bond k→j (V_j = h_k A_j, V_k = h_j A_k; every "X_k A_j + X_j A_k" pair is the
// W_k half plus the W_j half of docs/model.md §4, with the neighbour volume of shell_model.hpp):
//   f_t = μ/ξ (Π_k A_j + Π_j A_k) + μ ω [(B_k A_j + B_j A_k) e − (Bα_k A_j + Bα_j A_k) T_kj]
//   f_n = μ ω (S_k A_j + S_j A_k) γ
//   f_p = μ/ξ (Πb_k A_j + Πb_j A_k) + μ ω (Bb_k A_j + Bb_j A_k) e_b − ξ f_n / 2
//   f_d = −μ ω ξ (C_k A_j + C_j A_k) D
//   f_u += f_t t + f_n n,   f_r += f_p p + f_d n
// with the per-owner coefficients of `Coefficients` (Π, Πb set after phase 1 from θ, θb; the rest
// fixed). internal_forces runs the B, Bα, S, Bb and C terms of phase 2 inside phase 1's pass
// (dilatations_and_forces: the same bonds, the same gathered q_j) and only the Π terms after it
// (theta_forces).
//
// The bond loops are written without branches (μ selects, it does not skip) so that they
// vectorise over the bonds of a family; they are compiled for the baseline x86-64 and, on x86,
// also for AVX2+FMA and AVX-512 and picked once at run time from the CPU
// (request_isa forces one, for tests). Each owner's sums run in a
// fixed order for a given instruction set, so results do not depend on the thread count.
#pragma once
#include <string>
#include <cstdint>

#include "core/types.hpp"

namespace pdshell::kernel {

// Per-owner coefficients of phase 2, all multiplied by the owner's thickness h (so that
// "X_k A_j" is X times the neighbour volume V_j = h_k A_j). One 64-byte record per owner: the
// neighbour end of a bond is one gather per field from one cache line.
struct Coefficients {
  double pi;     // Π  = A d (2 a1 θ − a2 T) h
  double b;      // B  = 2 A b h
  double ba;     // Bα = 2 A b α h
  double s;      // S  = A Cs h / 2
  double pib;    // Πb = A d 2 ab θb h
  double bb;     // Bb = 2 A bb h
  double c;      // C  = A Ct h / 2
  double area;   // A
};
static_assert(sizeof(Coefficients) == 64);

struct Args {
  const double* q = nullptr;           // DOFs, 6 per point
  const double* T = nullptr;           // temperature change per point (read only when thermal)
  bool thermal = false;                // false: every T is 0 (the α T terms vanish exactly)
  const Index* owner_point = nullptr;
  bool one_owner_per_point = false;     // true: owner k is point k (owner_point is the identity)
  const Index* owner_offset = nullptr;  // point -> owners
  const double* owner_area = nullptr;
  const double* owner_thickness = nullptr;
  const double* alpha = nullptr;       // per owner
  const double* d = nullptr;           // per owner
  const BondIndex* offset = nullptr;   // owner -> bonds
  const Index* nbr = nullptr;
  const double* t = nullptr;           // 3 per bond
  const double* n = nullptr;           // 3 per bond
  const double* xi = nullptr;
  const double* inv_xi = nullptr;  // 1/ξ
  // Flat model: every bond's frame is t = (x_j − x_k)/|x_j − x_k|, n = `normal` (to round-off),
  // so the SIMD kernels compute it from the positions x (3 per point) instead of streaming t,
  // n and ξ. The scalar kernel streams them always.
  bool flat = false;
  const double* x = nullptr;
  double normal[3] = {0, 0, 0};
  // Flat in the plane z = const with normal (0, 0, 1): t_z = 0 and p = (−t_y, t_x, 0) are used
  // without forming them (SIMD kernels).
  bool planar = false;
  const std::uint8_t* intact = nullptr;
  BondIndex n_bonds = 0;  // the length of `intact` (the kernels read no state past it)
  const double* weight = nullptr;
  // Per bond k_n of the curvature coupling (ShellModel::bond_curvature), nullptr: none. Read by
  // the stored-frame paths only (a flat model has none).
  const double* kn = nullptr;
  bool unit_weight = false;            // true: every weight is 1 (the array is not read)
  // Per bond the dilatation weight ν of the surface correction (Bonds::dil_weight):
  // θ_k = d_k h_k Σ_j μ ν (e − α_k T_kj) A_j + 2 α_k T_k, likewise θb_k, and the Π terms of phase
  // 2 get the factor ν. nullptr: every ν = 1 (the seed's sums).
  const double* dil_weight = nullptr;
  // Per owner: 1 where its family has a ν ≠ 1 (the kernels read ν only there), with dil_weight.
  const std::uint8_t* dil_owner = nullptr;
  // Per bond the reverse bond's ν_jk (Bonds::dil_weight_rev), with dil_weight.
  const double* dil_weight_rev = nullptr;
  const Coefficients* coef = nullptr;  // per owner
  // Every owner's θ-independent coefficients are x A_k with the same x (one material and
  // thickness): `unit` holds x for b, ba, s, bb, c, and the SIMD kernels gather none of them.
  bool uniform_coef = false;
  // The bond weights and curvatures as the SIMD kernels read them: ω of owner k's bond c
  // (offset[k] <= c < offset[k + 1]) at family_weight[weight_start[k] + c − offset[k]], k_n
  // likewise at family_kn[kn_start[k] + …]. Families with the same values share one slice
  // (ShellModel::choose_kernel_paths), which stays in cache; without sharing these are `weight`
  // and `kn` with start = offset. The uniform path's ω are ω (m_k + m_j)/2 where owners without
  // energy of their own (m = 0) take part; the scalar kernel reads `weight` and `kn`.
  const double* family_weight = nullptr;
  const BondIndex* weight_start = nullptr;
  const double* family_kn = nullptr;
  const BondIndex* kn_start = nullptr;
  // The drilling penalty's reaction on u (ModelOptions::drilling_variational): −2 ω C D p per bond.
  bool drill_u = false;
  struct {
    double b = 0, ba = 0, s = 0, bb = 0, c = 0;
  } unit;
  // Every owner's area is exactly `area` (to the last bit: a built-in plate): the SIMD kernels
  // use the value instead of gathering A_j, which gives the same bits.
  bool one_area = false;
  double area = 0.0;
  double* f_owner =
      nullptr;  // per owner, 6: written by dilatations_and_forces, read by theta_forces
  // Not null: dilatations_and_forces also sets owner k's Π and Πb in pi_out[k] (the same record
  // as `coef`; phase 1 reads none of its Π fields) from θ_k, θb_k and the per-owner a1, a2, ab
  // (docs/model.md §4: Π = A d (2 a1 θ − a2 T) h, Πb = A d 2 ab θb h), saving a pass over the owners.
  // Null where θ is completed after phase 1 (a distributed model's halo).
  Coefficients* pi_out = nullptr;
  const double* a1 = nullptr;
  const double* a2 = nullptr;
  const double* ab = nullptr;
};

// The kernel paths of one model, decided when it is built (ShellModel::choose_kernel_paths)
// from the model and ModelOptions::kernel_paths: the bond frames stored, or from the positions
// of a flat or planar model (Args::flat, Args::planar), and the fast paths of Args
// (unit_weight, uniform_coef, one_area, one_owner_per_point). The scalar kernel has one path.
enum class Frames { stored = 0, flat = 1, planar = 2 };
struct Paths {
  Frames frames = Frames::stored;
  bool unit_weight = false, uniform_coef = false, one_area = false, one_owner_per_point = false;
};

using DilatationFn = void (*)(const Args& a, Index k0, Index k1, double* theta, double* theta_b);
using ForceFn = void (*)(const Args& a, Index p0, Index p1, double* f);
using PiFn = void (*)(const Args& a, Index k0, Index k1, const double* theta,
                      const double* theta_b);

// One model's kernels: the instantiation of each pass for its paths and the instruction set in
// force (isa()), looked up once in a table (kernels_for). Args must carry the same paths.
struct Kernels {
  // Phase 1 for owners [k0, k1): θ, θb.
  DilatationFn dilatations = nullptr;
  // Phase 1 for owners [k0, k1) together with the terms of phase 2 that do not depend on θ (B,
  // Bα, S, Bb, C; read from the θ-independent fields of `coef`): the forces and moments they
  // give owner k's point go to a.f_owner[6k .. 6k+5]. One pass over the bonds does both; only
  // the Π terms wait for θ. With a.pi_out it also sets Π and Πb (see Args::pi_out).
  DilatationFn dilatations_and_forces = nullptr;
  // The rest of phase 2 for points [p0, p1), after dilatations_and_forces and the Π, Πb fields
  // of `coef`: f[6p .. 6p+5] = Σ over p's owners of f_owner + their Π terms. Writes those
  // points only.
  ForceFn theta_forces = nullptr;
  // Π and Πb of owners [k0, k1) into a.pi_out from θ, θb (the pass that dilatations_and_forces
  // makes unnecessary where a.pi_out is set; the same arithmetic, so the same bits).
  PiFn pi_coefficients = nullptr;
};
Kernels kernels_for(const Paths& paths);

// The instruction set the kernels (and the implicit solver's triangular solves) run with:
// "avx512", "avx2" or "baseline", chosen at the first call.
const char* isa();
// Asks for an instruction set before the first kernel call (later requests are ignored):
// "baseline", "avx2" (where the CPU has it), anything else the best the CPU has. The
// executables pass PDSHELL_KERNEL_ISA (their one environment hook, for tests and benchmarks).
void request_isa(const std::string& name);

}  // namespace pdshell::kernel
