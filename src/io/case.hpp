// A case file (YAML) read into plain specs (CaseSpec: read_case_spec), and the Case that
// run/case_build.hpp builds from them: the point cloud, the loads and constraints per DOF and the
// settings the solvers see. docs/input.md lists every key with its unit and default.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/parts.hpp"
#include "loads/loads.hpp"
#include "model/shell_model.hpp"
#include "solver/explicit.hpp"
#include "solver/edge_loads.hpp"
#include "solver/static_problem.hpp"
#include "solver/quasi_static.hpp"

namespace pdshell {

class YamlMap;

struct OutputSettings {
  std::filesystem::path dir;  // default out/<case name>
  bool plots = true;
  bool vtu = true;
  // Quasi-static runs: a VTU every `series_every` steps (0: about 50 over the run) listed in
  // result.pvd, and damage maps (PNG, φ in [0, damage_range]) after the steps at `snapshots`.
  int series_every = 0;
  std::vector<double> snapshots;
  double damage_range = 0.37;
  // Probes (probes.csv): the mean DOFs of each probe's points over the steps; explicit runs
  // sample every `probe_every` steps.
  struct Probe {
    std::string name;
    std::vector<Index> points;  // material points, global indices
  };
  std::vector<Probe> probes;
  long probe_every = 1;
  // The output section's own keys (the probes' selections are the case reader's); the members'
  // initialisers are the defaults.
  void read(YamlMap& out);
};

struct Case {
  std::filesystem::path file;
  std::string name;
  PointCloud cloud;
  ModelOptions model;
  SolverSettings solver;
  QuasiStaticSettings quasi_static;  // solver.type: quasi_static
  ExplicitSettings explicit_dynamics;  // solver.type: explicit
  std::vector<double> initial_velocity;  // per global DOF (explicit; empty: at rest) [m/s, rad/s]
  OutputSettings output;
  // Resolved loads and constraints, per global DOF (size 6 n_points).
  std::vector<double> f_ext;
  std::vector<std::uint8_t> fixed;
  std::vector<double> prescribed;
  std::vector<LoadChannel> channels;  // loads / constraints with their own `history`
  // In-plane parts of edge loads on flat parts (`in_plane: consistent`): resolved into f_ext
  // (or their channel) once the model is built (solver/edge_loads.hpp: run/run.cpp, check_case, tests/test_util.hpp).
  std::vector<MembraneEdgeLoad> membrane_edge_loads;
  // Supports, for their reactions: "<part>.<edge>" (fixed or mirrored layers), "<part>.<group>"
  // (a mesh's clamped groups), "constraints.<i>"; per DOF (6 per point) the first support that
  // fixes it (−1: none).
  std::vector<std::string> support_names;
  std::vector<int> support_of;
  std::vector<std::string> warnings;  // for stderr: inputs that run, but maybe not as meant
};

// A probe as read: its name and selection (resolved to points by build_case).
struct ProbeSpec {
  Where where;
  std::string name;
  Selection selection;
};

// A case as read and validated: every section's plain description, nothing built yet.
struct CaseSpec {
  std::filesystem::path file;
  std::string where_file;  // the file as messages name it
  std::string name;
  ModelSection model;      // options, cracks included
  std::vector<Material> materials;
  std::vector<PartPlan> parts;  // in order (geometry/parts.hpp)
  bool want_ids = false;        // the case selects by mesh ids: the mesh parts keep id maps
  std::vector<RegionSpec> regions;
  std::vector<TemperatureSpec> temperatures;
  bool timed_temperature = false;  // one has a history: the explicit solver follows them
  std::vector<LoadSpec> loads;
  std::vector<ConstraintSpec> constraints;
  bool has_initial_velocity = false;
  std::vector<VelocitySpec> velocities;
  SolverSettings solver;
  QuasiStaticSettings quasi_static;
  ExplicitSettings explicit_dynamics;  // contact planes included
  OutputSettings output;               // probes: `probes` below
  std::vector<ProbeSpec> probes;
};

// Reads and validates a case; `overrides` are "dotted.key=value" strings (--set).
CaseSpec read_case_spec(const std::filesystem::path& file,
                        const std::vector<std::string>& overrides = {});
// Same, from YAML text (tests, fuzzing); `file` is only used in messages.
CaseSpec read_case_spec_text(const std::string& text, const std::string& file,
                             const std::vector<std::string>& overrides = {});

}  // namespace pdshell
