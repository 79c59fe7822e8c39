// A case's static problem on its model: what run_case, check_case and the tests solve.
#pragma once
#include "io/case.hpp"
#include "solver/static_problem.hpp"

namespace pdshell {

// The case's loads, constraints, channels and supports on `model`, with the consistent in-plane
// edge loads (c.membrane_edge_loads, solver/edge_loads.hpp) resolved on the model; `edge_miss`
// (optional) gets how far their boundary forces missed the loads' resultant before scaling.
// Copies the case's arrays; make_problem moves them (a run needs the case no more).
StaticProblem case_problem(const ShellModel& model, const Case& c, double* edge_miss = nullptr);
StaticProblem make_problem(const ShellModel& model, Case& c, double* edge_miss = nullptr);

}  // namespace pdshell
