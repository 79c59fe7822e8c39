// Helpers shared by the tests: small models built from YAML text.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "io/case.hpp"
#include "run/case_build.hpp"
#include "run/problem.hpp"
#include "model/shell_model.hpp"
#include "model/stiffness.hpp"
#include "solver/static_problem.hpp"
#include "solver/adr.hpp"
#include "solver/implicit.hpp"
#include "solver/quasi_static.hpp"

namespace pdshell::test {

// A plate case: n×n points on [0, L]², thickness h, E = 200 GPa.
inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

inline std::string plate_yaml(int n, double L, double h, double nu, const std::string& extra = "",
                              const std::string& clamped = "[]", double alpha = 0.0) {
  return "material: {E: 200.0e9, nu: " + num(nu) + ", alpha: " +
         num(alpha) + "}\n" + "shell:\n  geometry: {type: plate, length: " +
         num(L) + ", width: " + num(L) + ", nx: " + std::to_string(n) +
         ", ny: " + std::to_string(n) + "}\n  thickness: " + num(h) +
         "\n  clamped: " + clamped + "\n" + extra;
}

struct Built {
  Case c;
  ShellModel model;
  // The static problem of the case; refers to `model`, so use it while this object lives.
  StaticProblem problem() const { return case_problem(model, c); }  // as run_case
};

// A case file of the repository (path relative to its root), with --set style overrides.
inline Built build_file(const std::string& relative_path,
                        const std::vector<std::string>& overrides = {}) {
#ifdef PDSHELL_SOURCE_DIR
  const std::string root = PDSHELL_SOURCE_DIR;
#else
  const std::string root = ".";
#endif
  Case c = read_case(root + "/" + relative_path, overrides);
  ShellModel model(c.cloud, c.model);
  return Built{std::move(c), std::move(model)};
}

inline Built build(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  Case c = read_case_text(yaml, "test.yaml", overrides);
  ShellModel model(c.cloud, c.model);
  return Built{std::move(c), std::move(model)};
}

// max |K + ∂f/∂q| / max |K| of the assembled bond stiffness K (a non-variational drilling
// term's rows unsymmetric) against the force kernel's Jacobian, column by column (f is linear in
// q), over the rows `rows` selects: all, the translations' (DOFs 0–2) or the rotations' (3–5).
// The dilatation terms are not in K: a1 = 0 makes the translation rows exact, ab = 0 the rotation
// rows.
enum class Rows { all, translations, rotations };
inline double kernel_jacobian_error(const ShellModel& m, Rows rows = Rows::all) {
  std::vector<std::int64_t> map(m.n_dofs());
  for (std::int64_t i = 0; i < m.n_dofs(); ++i) map[i] = i;
  const Eigen::MatrixXd K = Eigen::MatrixXd(assemble_bond_stiffness(m, map, m.n_dofs(), false));
  std::vector<double> q(m.n_dofs(), 0.0), f(m.n_dofs()), f0(m.n_dofs());
  m.internal_forces(q.data(), f0.data());
  double err = 0.0;
  for (std::int64_t j = 0; j < m.n_dofs(); ++j) {
    q[j] = 1.0;
    m.internal_forces(q.data(), f.data());
    q[j] = 0.0;
    for (std::int64_t i = 0; i < m.n_dofs(); ++i) {
      if ((rows == Rows::translations && i % 6 >= 3) || (rows == Rows::rotations && i % 6 < 3))
        continue;
      err = std::max(err, std::abs(-(f[i] - f0[i]) - K(i, j)));
    }
  }
  return err / K.cwiseAbs().maxCoeff();
}

}  // namespace pdshell::test
