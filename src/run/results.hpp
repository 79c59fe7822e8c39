// What a run writes, gathered from one process or many: the results (points.csv, result.vtu,
// summary.json, checkpoints) and the probes (probes.csv). Every member of Results is collective.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "io/output.hpp"
#include "model/resultants.hpp"
#include "model/shell_model.hpp"
#include "parallel/partition.hpp"
#include "solver/explicit.hpp"
#include "solver/reactions.hpp"
#include "solver/static_problem.hpp"

namespace pdshell {

// Where written results come from: the one model of a serial run, or (distributed) the owned
// points of every process gathered on rank 0 in global order, which alone writes — the same
// files as a serial run. Every member is collective: all processes call it.
struct Results {
  const ShellModel& model;
  const Partition* part = nullptr;
  PointCloud* global = nullptr;  // distributed: the whole cloud (temperatures refreshed here)
  Fingerprint fingerprint;       // of the global case: checkpoints carry it
  const StaticProblem* pb = nullptr;  // for the mirrored layers, halo exchange and reactions

  bool writes() const { return !part || part->comm.rank() == 0; }
  // q with its mirrored layers expanded and (distributed) its halo refreshed.
  std::vector<double> expanded(const std::vector<double>& q) const {
    std::vector<double> qe = q;
    pb->expand(qe.data());
    pb->exchange(qe.data());
    return qe;
  }
  // Support reactions at q under load_factor · f_ext (collective).
  std::vector<Reaction> reactions(const std::vector<double>& q, double load_factor = 1.0) const {
    const std::vector<double> qe = expanded(q);
    std::vector<Reaction> r = compute_reactions(*pb, qe.data(), load_factor);
    r.push_back(applied_loads(*pb, load_factor));
    return r;
  }
  // Global q, φ and resultants on rank 0 (and the global cloud's temperatures).
  void gather(const std::vector<double>& q, std::vector<double>& gq, std::vector<double>& phi,
              Resultants* res = nullptr) const {
    const auto& cl = model.cloud();
    const std::vector<double> d = model.damage();
    constexpr int F = Resultants::kFields;
    constexpr int w = kDofsPerPoint + 2 + F;
    const std::vector<double> qe = expanded(q);
    const Resultants local = compute_resultants(
        model, qe.data(), [&](double* v, int stride) { part->exchange_points(v, stride); });
    std::vector<double> mine(std::size_t(w) * part->n_owned);
    for (Index P = 0; P < part->n_owned; ++P) {
      for (int a = 0; a < kDofsPerPoint; ++a) mine[w * P + a] = q[kDofsPerPoint * P + a];
      mine[w * P + 6] = d[P];
      mine[w * P + 7] = cl.temperature[P];
      for (int f = 0; f < F; ++f) mine[w * P + 8 + f] = local.values[std::size_t(F) * P + f];
    }
    const std::vector<double> all = part->gather_points(mine.data(), w);
    if (!writes()) return;
    const Index n = part->n_global_points();
    gq.resize(std::size_t(kDofsPerPoint) * n);
    phi.resize(n);
    if (res) res->values.resize(std::size_t(F) * n);
    for (Index p = 0; p < n; ++p) {
      for (int a = 0; a < kDofsPerPoint; ++a) gq[kDofsPerPoint * p + a] = all[w * p + a];
      phi[p] = all[w * p + 6];
      global->temperature[p] = all[w * p + 7];
      if (res)
        for (int f = 0; f < F; ++f) res->values[std::size_t(F) * p + f] = all[w * p + 8 + f];
    }
  }
  void points_csv(const std::filesystem::path& path, const std::vector<double>& q) const {
    if (!part) return write_points_csv(path, model, q);
    std::vector<double> gq, phi;
    Resultants res;
    gather(q, gq, phi, &res);
    if (writes()) write_points_csv(path, *global, gq, phi, res);
  }
  void vtu(const std::filesystem::path& path, const std::vector<double>& q) const {
    if (!part) return write_result_vtu(path, model, q);
    std::vector<double> gq, phi;
    Resultants res;
    gather(q, gq, phi, &res);
    if (writes()) write_result_vtu(path, *global, gq, phi, res);
  }
  void summary(const std::filesystem::path& path, const SolveResult& res, const RunInfo& info,
               const std::vector<Reaction>& reactions) const {
    if (!part) return write_summary(path, model, res, info, reactions);
    std::int64_t broken = 0;
    for (auto s : model.bonds().intact) broken += s == 0;
    broken = part->comm.sum(broken);
    SolveResult g = res;
    std::vector<double> phi;
    gather(res.q, g.q, phi);
    if (writes()) write_summary(path, *global, part->n_global_bonds(), broken, g, info, reactions);
  }
  // Checkpoints hold the global state (any process count can continue them).
  void checkpoint(const std::filesystem::path& path, const ExplicitState& s) const {
    if (!part) return write_checkpoint(path, s, fingerprint);
    ExplicitState g = s;
    g.q = part->gather_points(s.q.data(), kDofsPerPoint);
    g.v = part->gather_points(s.v.data(), kDofsPerPoint);
    g.intact = part->gather_bonds(s.intact);
    if (writes()) write_checkpoint(path, g, fingerprint);
  }
  ExplicitState restart(const std::filesystem::path& path) const {
    if (!part) return read_checkpoint(path, model.n_dofs(), model.bonds().n_bonds(), fingerprint);
    ExplicitState s = read_checkpoint(path, std::int64_t{kDofsPerPoint} * part->n_global_points(),
                                      part->n_global_bonds(), fingerprint);
    s.q = part->local_points(s.q, kDofsPerPoint);
    s.v = part->local_points(s.v, kDofsPerPoint);
    s.intact = part->local_bonds(s.intact, model.bonds().offset);
    return s;
  }
};

// Probes (output.probes): the mean DOFs of each probe's points, sampled as a run goes and
// written to probes.csv (step, time, factor, <probe>.ux … <probe>.rz). Distributed: each process
// adds its owned points' values; one sum gives them all (collective).
struct ProbeSampler {
  struct Entry {
    Index local;  // point of this process's cloud
    int probe;
  };
  std::vector<std::string> names;
  std::vector<double> inv_count;  // 1 / points per probe
  std::vector<Entry> entries;
  const Partition* part = nullptr;
  std::vector<std::vector<double>> rows;

  ProbeSampler(const std::vector<OutputSettings::Probe>& probes, const Partition* p) : part(p) {
    std::vector<std::vector<int>> of;  // global point -> probes
    for (std::size_t k = 0; k < probes.size(); ++k) {
      names.push_back(probes[k].name);
      inv_count.push_back(1.0 / double(probes[k].points.size()));
      for (Index g : probes[k].points) {
        if (std::size_t(g) >= of.size()) of.resize(std::size_t(g) + 1);
        of[g].push_back(int(k));
      }
    }
    const Index n_local = part ? part->n_owned : Index(of.size());
    for (Index P = 0; P < n_local; ++P) {
      const Index g = part ? part->global_point[P] : P;
      if (std::size_t(g) < of.size())
        for (int k : of[g]) entries.push_back({P, k});
    }
  }
  bool empty() const { return names.empty(); }
  void sample(long step, double time, double factor, const std::vector<double>& q) {
    if (empty()) return;
    std::vector<double> v(kDofsPerPoint * names.size(), 0.0);
    for (const auto& e : entries)
      for (int a = 0; a < kDofsPerPoint; ++a)
        v[kDofsPerPoint * e.probe + a] += q[std::size_t(kDofsPerPoint) * e.local + a];
    if (part) part->comm.sum(v.data(), int(v.size()));
    std::vector<double> row = {double(step), time, factor};
    for (std::size_t i = 0; i < v.size(); ++i) row.push_back(v[i] * inv_count[i / kDofsPerPoint]);
    rows.push_back(std::move(row));
  }
  void write(const std::filesystem::path& path) const {
    if (empty()) return;
    std::vector<std::string> cols = {"step", "time", "factor"};
    for (const auto& n : names)
      for (const char* d : kDofNames) cols.push_back(n + "." + d);
    write_csv_rows(path, cols, rows);
  }
};

}  // namespace pdshell
