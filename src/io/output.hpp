// Writes a run's results: points.csv, result.vtu, summary.json and PNG maps and curves (via
// tools/plot_fields.py, plot_history.py and Debian's matplotlib). Every file appears complete or
// not at all.
#pragma once
#include <sys/types.h>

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
// A plot script (tools/*.py, run by /usr/bin/python3 with an argument vector) running in the
// background, its output in a hidden file in the plot folder; finish() waits for it and returns
// its one-line note (empty on success). The destructor waits too.
class PlotJob {
 public:
  PlotJob() = default;
  PlotJob(const std::string& script, const std::vector<std::string>& args,
          const std::filesystem::path& dir);
  PlotJob(PlotJob&& o) noexcept;
  PlotJob& operator=(PlotJob&& o) noexcept;
  PlotJob(const PlotJob&) = delete;
  PlotJob& operator=(const PlotJob&) = delete;
  ~PlotJob();
  std::string finish();

 private:
  pid_t pid_ = -1;
  std::filesystem::path log_;
  std::string note_;
};
// Field maps of a points.csv (tools/plot_fields.py); `banner`: a failure note drawn on every map
// (the run's stop reason), none if empty; with a history.csv / energy.csv, the same process also
// draws load_displacement.png / energy.png (one Python start instead of two). make_plots waits
// and returns the note.
PlotJob start_plots(const std::filesystem::path& points_csv, const std::filesystem::path& dir,
                    const std::string& title, const std::string& banner = "",
                    const std::filesystem::path& history_csv = {},
                    const std::filesystem::path& energy_csv = {});
std::string make_plots(const std::filesystem::path& points_csv, const std::filesystem::path& dir,
                       const std::string& title, const std::string& banner = "");
// load_displacement.png from a quasi-static history.csv and/or energy.png from an explicit
// run's energy.csv alone (tools/plot_history.py; an empty path: not that one); returns the note.
std::string make_history_plots(const std::filesystem::path& dir,
                               const std::filesystem::path& history_csv,
                               const std::filesystem::path& energy_csv, const std::string& title,
                               const std::string& banner = "");
// Damage maps (φ in [0, range]) of quasi-static snapshots: one damage_t<time>.png per CSV and
// damage_maps.png with all of them (tools/plot_damage.py); returns a note (empty on success).
std::string make_damage_maps(const std::vector<std::filesystem::path>& csvs,
                             const std::vector<double>& times, const std::filesystem::path& dir,
                             const std::string& title, double range);

}  // namespace pdshell
