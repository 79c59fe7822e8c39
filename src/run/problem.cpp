#include "run/problem.hpp"

#include "solver/edge_loads.hpp"

namespace pdshell {
namespace {

template <class C>
StaticProblem problem_from(const ShellModel& model, C&& c, double* edge_miss) {
  StaticProblem pb;
  pb.model = &model;
  pb.f_ext = std::forward<C>(c).f_ext;
  pb.fixed = std::forward<C>(c).fixed;
  pb.prescribed = std::forward<C>(c).prescribed;
  pb.channels = std::forward<C>(c).channels;
  pb.support_names = c.support_names;
  pb.support_of = c.support_of;
  const double miss = add_membrane_edge_loads(model, c.membrane_edge_loads, pb.f_ext, &pb.channels);
  if (edge_miss) *edge_miss = miss;
  return pb;
}

}  // namespace

StaticProblem case_problem(const ShellModel& model, const Case& c, double* edge_miss) {
  return problem_from(model, c, edge_miss);
}

StaticProblem make_problem(const ShellModel& model, Case& c, double* edge_miss) {
  return problem_from(model, std::move(c), edge_miss);
}

}  // namespace pdshell
