#include "io/output.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <utility>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/json.hpp"
#include "io/vtu.hpp"

#ifndef PDSHELL_SOURCE_DIR
#define PDSHELL_SOURCE_DIR "."
#endif

namespace pdshell {
namespace {

std::vector<Index> real_points(const PointCloud& cloud) {
  std::vector<Index> pts;
  for (Index p = 0; p < cloud.n_points(); ++p)
    if (!cloud.fictitious[p]) pts.push_back(p);
  return pts;
}

}  // namespace

Resultants model_resultants(const ShellModel& model, const std::vector<double>& q) {
  std::vector<double> qe = q;
  expand_ghosts(model.cloud().ghosts, qe.data());
  return compute_resultants(model, qe.data());
}

void write_points_csv(const std::filesystem::path& path, const ShellModel& model,
                      const std::vector<double>& q) {
  write_points_csv(path, model.cloud(), q, model.damage(), model_resultants(model, q));
}

void write_points_csv(const std::filesystem::path& path, const PointCloud& cloud,
                      const std::vector<double>& q, const std::vector<double>& phi,
                      const Resultants& res) {
  const auto pts = real_points(cloud);
  std::vector<std::string> names = {"x", "y", "z", "ux", "uy", "uz", "rx", "ry", "rz",
                                    "damage", "part", "joint", "thickness", "temperature"};
  const std::size_t n_base = names.size();
  const bool has_res = !res.values.empty();
  if (has_res)
    for (const char* f : Resultants::kNames) names.push_back(f);
  std::vector<std::vector<double>> cols(names.size(), std::vector<double>(pts.size()));
  for (std::size_t m = 0; m < pts.size(); ++m) {
    const Index p = pts[m];
    const Index o = cloud.owner_offset[p];
    for (int a = 0; a < 3; ++a) cols[a][m] = cloud.x[p][a];
    for (int a = 0; a < kDofsPerPoint; ++a) cols[3 + a][m] = q[kDofsPerPoint * p + a];
    cols[9][m] = phi[p];
    cols[10][m] = cloud.owner_part[o];
    cols[11][m] = cloud.owner_offset[p + 1] - cloud.owner_offset[p] > 1 ? 1.0 : 0.0;
    cols[12][m] = cloud.owner_thickness[o];
    cols[13][m] = cloud.temperature[p];
    if (has_res)
      for (int f = 0; f < Resultants::kFields; ++f)
        cols[n_base + f][m] = res.values[std::size_t(Resultants::kFields) * p + f];
  }
  std::vector<const std::vector<double>*> data;
  for (auto& c : cols) data.push_back(&c);
  write_csv(path, names, data);
}

void write_result_vtu(const std::filesystem::path& path, const ShellModel& model,
                      const std::vector<double>& q) {
  write_result_vtu(path, model.cloud(), q, model.damage(), model_resultants(model, q));
}

void write_result_vtu(const std::filesystem::path& path, const PointCloud& cloud,
                      const std::vector<double>& q, const std::vector<double>& phi,
                      const Resultants& res) {
  const auto pts = real_points(cloud);
  std::vector<std::array<double, 3>> x(pts.size());
  PointField disp{"displacement", 3, std::vector<double>(3 * pts.size())};
  PointField rot{"rotation", 3, std::vector<double>(3 * pts.size())};
  PointField dmg{"damage", 1, std::vector<double>(pts.size())};
  PointField thk{"thickness", 1, std::vector<double>(pts.size())};
  PointField tmp{"temperature", 1, std::vector<double>(pts.size())};
  PointField nrm{"normal", 3, std::vector<double>(3 * pts.size())};
  PointField area{"area", 1, std::vector<double>(pts.size())};
  // Axis 1 of the local frame of the resultants (axis 2 = normal × tangent).
  PointField tan{"tangent", 3, std::vector<double>(3 * pts.size())};
  IntPointField part{"part", std::vector<int32_t>(pts.size())};
  IntPointField joint{"joint", std::vector<int32_t>(pts.size())};
  std::vector<std::int64_t> out_of(cloud.n_points(), -1);  // cloud point -> output point
  for (std::size_t m = 0; m < pts.size(); ++m) {
    const Index p = pts[m];
    const Index o = cloud.owner_offset[p];
    out_of[p] = static_cast<std::int64_t>(m);
    for (int a = 0; a < 3; ++a) {
      x[m][a] = cloud.x[p][a];
      disp.values[3 * m + a] = q[kDofsPerPoint * p + a];
      rot.values[3 * m + a] = q[kDofsPerPoint * p + 3 + a];
      nrm.values[3 * m + a] = cloud.owner_normal[o][a];
      tan.values[3 * m + a] = cloud.owner_tangent[o][a];
    }
    dmg.values[m] = phi[p];
    thk.values[m] = cloud.owner_thickness[o];
    tmp.values[m] = cloud.temperature[p];
    area.values[m] = cloud.owner_area[o];
    part.values[m] = cloud.owner_part[o];
    joint.values[m] = cloud.owner_offset[p + 1] - cloud.owner_offset[p] > 1 ? 1 : 0;
  }
  // Resultants in the local frame (tangent = axis 1): N, M as (11, 22, 12), Q as (1, 2).
  std::vector<PointField> fields = {disp, rot, dmg, thk, tmp, nrm, area, tan};
  if (!res.values.empty()) {
    constexpr int F = Resultants::kFields;
    PointField N{"membrane_force", 3, std::vector<double>(3 * pts.size())};
    PointField M{"bending_moment", 3, std::vector<double>(3 * pts.size())};
    PointField Q{"shear_force", 2, std::vector<double>(2 * pts.size())};
    PointField vt{"von_mises_top", 1, std::vector<double>(pts.size())};
    PointField vb{"von_mises_bottom", 1, std::vector<double>(pts.size())};
    for (std::size_t m = 0; m < pts.size(); ++m) {
      const double* v = &res.values[std::size_t(F) * pts[m]];
      for (int a = 0; a < 3; ++a) N.values[3 * m + a] = v[a], M.values[3 * m + a] = v[3 + a];
      Q.values[2 * m] = v[6], Q.values[2 * m + 1] = v[7];
      vt.values[m] = v[8], vb.values[m] = v[9];
    }
    for (auto* f : {&N, &M, &Q, &vt, &vb}) fields.push_back(std::move(*f));
  }
  // The parts' surface cells (those between real points), then a vertex for every real point in
  // none of them (parts without cells, a single row), so that every point renders.
  VtuCells cells;
  std::vector<std::uint8_t> in_cell(pts.size(), 0);
  for (Index c = 0; c < cloud.n_cells(); ++c) {
    const Index b = cloud.cell_offset[c], e = cloud.cell_offset[c + 1];
    bool real = true;
    for (Index k = b; k < e; ++k) real = real && out_of[cloud.cell_points[k]] >= 0;
    if (!real) continue;
    for (Index k = b; k < e; ++k) {
      cells.connectivity.push_back(out_of[cloud.cell_points[k]]);
      in_cell[out_of[cloud.cell_points[k]]] = 1;
    }
    cells.types.push_back(cloud.cell_type[c]);
    cells.offsets.push_back(static_cast<std::int64_t>(cells.connectivity.size()));
  }
  for (std::size_t m = 0; m < pts.size(); ++m) {
    if (in_cell[m]) continue;
    cells.connectivity.push_back(static_cast<std::int64_t>(m));
    cells.types.push_back(1);  // VTK_VERTEX
    cells.offsets.push_back(static_cast<std::int64_t>(cells.connectivity.size()));
  }
  write_vtu(path, x, fields, {part, joint}, cells);
}

void write_summary(const std::filesystem::path& path, const ShellModel& model,
                   const SolveResult& result, const RunInfo& info,
                   const std::vector<Reaction>& reactions) {
  std::int64_t broken = 0;
  for (auto s : model.bonds().intact) broken += s == 0;
  write_summary(path, model.cloud(), model.bonds().n_bonds(), broken, result, info, reactions);
}

void write_summary(const std::filesystem::path& path, const PointCloud& cloud,
                   std::int64_t n_bonds, std::int64_t n_broken, const SolveResult& result,
                   const RunInfo& info, const std::vector<Reaction>& reactions) {
  const auto pts = real_points(cloud);
  std::vector<double> maxabs(kDofsPerPoint, 0.0);
  for (Index p : pts)
    for (int a = 0; a < kDofsPerPoint; ++a)
      maxabs[a] = std::max(maxabs[a], std::abs(result.q[kDofsPerPoint * p + a]));
  JsonWriter j;
  j.add("case", info.case_name)
      .add("case_file", info.case_file.string())
      .add("solver", result.solver)
      .add(info.dynamic ? "steps" : "iterations", static_cast<std::int64_t>(result.iterations));
  if (!info.dynamic) j.add("final_residual", result.residual);
  j.add("solve_wall_s", result.wall_s)
      .add("setup_wall_s", result.setup_s)
      .add("total_wall_s", info.total_wall_s)
      .add("stop_reason", result.stop_reason)
      .add("points", static_cast<std::int64_t>(pts.size()))
      .add("fictitious_points", static_cast<std::int64_t>(cloud.n_points() - pts.size()))
      .add("bonds", n_bonds)
      .add("broken_bonds", n_broken)
      .add("dofs", std::int64_t{kDofsPerPoint} * cloud.n_points());
  if (info.dynamic) {
    j.add("dt", info.dt).add("end_time", info.end_time);
    j.begin_object("energy")
        .add("kinetic", info.kinetic)
        .add("strain", info.strain)
        .add("contact", info.contact)
        .add("external_work", info.external_work)
        .add("balance", info.kinetic + info.strain + info.contact - info.external_work)
        .end_object();
  }
  j.begin_object("max_abs");
  for (int a = 0; a < kDofsPerPoint; ++a) j.add(kDofNames[a], maxabs[a]);
  j.end_object();
  if (!reactions.empty()) {
    // Support reactions (force [N], moment about the origin [N m], global axes) and the
    // applied loads: Σ reactions + applied = 0 at equilibrium.
    j.begin_object("reactions");
    for (const auto& r : reactions) {
      j.begin_object(r.name);
      j.add("force", std::vector<double>{r.force[0], r.force[1], r.force[2]});
      j.add("moment", std::vector<double>{r.moment[0], r.moment[1], r.moment[2]});
      j.end_object();
    }
    j.end_object();
  }
  const std::string text = j.str() + "\n";
  write_file_atomic(path, [&](std::ostream& os) { os << text; });
}

namespace {

// Starts `/usr/bin/python3 tools/<script> <args...>` as a child process with an argument vector
// (no shell: names and paths reach the script as they are), its output going to `log`; returns
// its pid, or -1 with the reason in `note`.
pid_t spawn_tool(const std::string& script_name, const std::vector<std::string>& args,
                 const std::filesystem::path& log, std::string& note) {
  const char* env = std::getenv("PDSHELL_TOOLS");
  const std::filesystem::path tools = env ? env : std::filesystem::path(PDSHELL_SOURCE_DIR) / "tools";
  const auto script = tools / script_name;
  const std::string python = "/usr/bin/python3";
  if (!std::filesystem::exists(python)) {
    note = "plots skipped: /usr/bin/python3 not found";
    return -1;
  }
  if (!std::filesystem::exists(script)) {
    note = "plots skipped: " + script.string() + " not found";
    return -1;
  }
  std::vector<std::string> argv_s = {python, script.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) {
    note = "plots skipped: cannot start python (" + std::string(std::strerror(err)) + ")";
    return -1;
  }
  return pid;
}

}  // namespace

PlotJob::PlotJob(const std::string& script, const std::vector<std::string>& args,
                 const std::filesystem::path& dir)
    : log_(dir / ("." + script + ".log")) {
  pid_ = spawn_tool(script, args, log_, note_);
}

PlotJob::PlotJob(PlotJob&& o) noexcept
    : pid_(std::exchange(o.pid_, -1)), log_(std::move(o.log_)), note_(std::move(o.note_)) {}

PlotJob& PlotJob::operator=(PlotJob&& o) noexcept {
  if (this != &o) {
    finish();
    pid_ = std::exchange(o.pid_, -1);
    log_ = std::move(o.log_);
    note_ = std::move(o.note_);
  }
  return *this;
}

PlotJob::~PlotJob() { finish(); }

std::string PlotJob::finish() {
  if (pid_ < 0) return note_;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  std::string out;
  {
    std::ifstream in(log_, std::ios::binary);
    out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::error_code ec;
  std::filesystem::remove(log_, ec);
  while (!out.empty() && out.back() == '\n') out.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) out = "plots failed: " + out;
  return note_ = out;  // the script prints a note when matplotlib is missing
}

PlotJob start_plots(const std::filesystem::path& points_csv, const std::filesystem::path& dir,
                    const std::string& title, const std::string& banner,
                    const std::filesystem::path& history_csv,
                    const std::filesystem::path& energy_csv) {
  std::vector<std::string> args = {points_csv.string(), dir.string(), "--title=" + title};
  if (!banner.empty()) args.push_back("--banner=" + banner);
  if (!history_csv.empty()) args.push_back("--history=" + history_csv.string());
  if (!energy_csv.empty()) args.push_back("--energy=" + energy_csv.string());
  return PlotJob("plot_fields.py", args, dir);
}

std::string make_plots(const std::filesystem::path& points_csv, const std::filesystem::path& dir,
                       const std::string& title, const std::string& banner) {
  return start_plots(points_csv, dir, title, banner).finish();
}

std::string make_history_plots(const std::filesystem::path& dir,
                               const std::filesystem::path& history_csv,
                               const std::filesystem::path& energy_csv, const std::string& title,
                               const std::string& banner) {
  std::vector<std::string> args = {dir.string(), "--title=" + title};
  if (!history_csv.empty()) args.push_back("--history=" + history_csv.string());
  if (!energy_csv.empty()) args.push_back("--energy=" + energy_csv.string());
  if (!banner.empty()) args.push_back("--banner=" + banner);
  return PlotJob("plot_history.py", args, dir).finish();
}

std::string make_damage_maps(const std::vector<std::filesystem::path>& csvs,
                             const std::vector<double>& times, const std::filesystem::path& dir,
                             const std::string& title, double range) {
  std::vector<std::string> args = {dir.string(), "--title=" + title, "--range",
                                   fmt::format("{}", range)};
  for (std::size_t i = 0; i < csvs.size(); ++i)
    args.push_back(fmt::format("{}={:.6g}", csvs[i].string(), times[i]));
  return PlotJob("plot_damage.py", args, dir).finish();
}

}  // namespace pdshell
