// Writes a run's results: points.csv, result.vtu, summary.json and PNG maps (via
// tools/plot_fields.py and Debian's matplotlib). Every file appears complete or not at all.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "io/case.hpp"
#include "model/resultants.hpp"
#include "model/shell_model.hpp"
#include "solver/reactions.hpp"
#include "solver/static_problem.hpp"

namespace pdshell {

struct RunInfo {
  std::string case_name;
  std::filesystem::path case_file;
  double total_wall_s = 0.0;
  // Explicit runs: the step, end time and the last energy row [J] (no residual: none is solved).
  bool dynamic = false;
  double dt = 0.0, end_time = 0.0;
  double kinetic = 0.0, strain = 0.0, contact = 0.0, external_work = 0.0;
};

// points.csv and result.vtu hold the stress resultants too (model/resultants.hpp), computed
// here from q (its mirrored layers expanded first).
void write_points_csv(const std::filesystem::path& path, const ShellModel& model,
                      const std::vector<double>& q);
void write_result_vtu(const std::filesystem::path& path, const ShellModel& model,
                      const std::vector<double>& q);
void write_summary(const std::filesystem::path& path, const ShellModel& model,
                   const SolveResult& result, const RunInfo& info,
                   const std::vector<Reaction>& reactions = {});
// The same from the point data, the DOFs q, the damage φ and the resultants per point (a
// distributed run's results gathered on rank 0, with the whole cloud; no resultants: empty);
// n_bonds / n_broken: directed bonds.
void write_points_csv(const std::filesystem::path& path, const PointCloud& cloud,
                      const std::vector<double>& q, const std::vector<double>& phi,
                      const Resultants& res);
void write_result_vtu(const std::filesystem::path& path, const PointCloud& cloud,
                      const std::vector<double>& q, const std::vector<double>& phi,
                      const Resultants& res);
void write_summary(const std::filesystem::path& path, const PointCloud& cloud,
                   std::int64_t n_bonds, std::int64_t n_broken, const SolveResult& result,
                   const RunInfo& info, const std::vector<Reaction>& reactions = {});
// The resultants of the model at q (a copy of q with the mirrored layers expanded).
Resultants model_resultants(const ShellModel& model, const std::vector<double>& q);
// Runs the plot script; returns a one-line note (empty on success).
std::string make_plots(const std::filesystem::path& points_csv, const std::filesystem::path& dir,
                       const std::string& title);
// Damage maps (φ in [0, range]) of quasi-static snapshots: one damage_t<time>.png per CSV and
// damage_maps.png with all of them (tools/plot_damage.py); returns a note (empty on success).
std::string make_damage_maps(const std::vector<std::filesystem::path>& csvs,
                             const std::vector<double>& times, const std::filesystem::path& dir,
                             const std::string& title, double range);

}  // namespace pdshell
