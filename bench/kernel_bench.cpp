// Force-kernel throughput: bond evaluations per second on a flat plate and on a curved
// (cylinder_panel) shell of the same size — default 1000×1000 = 10⁶ points, set PDSHELL_BENCH_N
// for another size — with 1 and 2 OpenMP threads. tools/bench.sh runs it with the STREAM triad
// and prints the table of docs/performance.md.
//   build/bench/pdshell_bench --benchmark_counters_tabular=true [--benchmark_filter=Plate]
// Run one geometry per process (--benchmark_filter) for a clean "rss_B/bond": a model is built
// on first use only, and the resident set is read right after it is built.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <string>

#include "io/case.hpp"
#include "run/case_build.hpp"
#include "model/shell_model.hpp"

using namespace pdshell;

namespace {

// Resident set (VmRSS) and its peak (VmHWM) of this process [bytes].
std::size_t proc_status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::strtoull(line.c_str() + std::strlen(key), nullptr, 10);
  return 0;
}

struct Built {
  std::unique_ptr<ShellModel> model;
  double rss = 0.0, hwm = 0.0, rss_before = 0.0;
};

template <class T>
constexpr double bytes_of(const std::vector<T>&) {
  return sizeof(T);
}

// Bytes one internal-force evaluation streams from memory per directed bond, from the element
// types of the arrays the two passes read (force_kernel_simd.inc): both passes read nbr, intact,
// 1/ξ and, unless the model is flat, t and n; the first (dilatations with the θ-independent
// forces) also ξ (not flat), ω (unless every ω = 1 or the families share them) and the curved
// model's k_n (unless shared). Per-owner and per-point arrays (read and written once per pass)
// are spread over the bonds per owner. Neighbour data (q_j, x_j, A_j, the j
// constants) are gathers that the lattice order keeps in cache; not counted.
double streamed_bytes_per_bond(const ShellModel& m) {
  const Bonds& b = m.bonds();
  const PointCloud& c = m.cloud();
  const OwnerConstants& k = m.constants();
  const bool flat = m.flat_frames();
  const double frames = flat ? 0.0 : 3 * bytes_of(b.t) + 3 * bytes_of(b.n);
  const double per_pass = bytes_of(b.nbr) + bytes_of(b.intact) + bytes_of(b.inv_xi) + frames;
  const bool streamed_w = !m.unit_weights() && m.weight_store_values() == 0;
  const bool streamed_kn = !m.bond_curvature().empty() && m.curvature_store_values() == 0;
  const double bond = 2 * per_pass + (flat ? 0.0 : bytes_of(b.xi)) +
                      (streamed_w ? bytes_of(b.weight) : 0.0) +
                      (streamed_kn ? bytes_of(m.bond_curvature()) : 0.0);
  const double d = sizeof(double), q = kDofsPerPoint * d, x = flat ? 3 * d : 0.0;
  // Pass 1 per owner (dilatations_and_forces): offset, owner_point, α, h, d, T, q_k (x_k when
  // flat), the coefficient record read; θ, θb and the 6 θ-independent forces written.
  const double owner1 = bytes_of(b.offset) + bytes_of(c.owner_point) + bytes_of(k.alpha) +
                        bytes_of(c.owner_thickness) + bytes_of(k.d) + d + q + x +
                        sizeof(kernel::Coefficients) + 2 * d + q;
  // Owner loop between the passes: A, h, d, a1, θ, a2, T, ab, θb, owner_point read; Π and Πb
  // written into the 64-byte coefficient record (its line read and written).
  const double owner_mid = 9 * d + bytes_of(c.owner_point) + 2 * sizeof(kernel::Coefficients);
  // Pass 2 per owner (theta_forces): offset, the coefficient record and the 6 forces of pass 1;
  // per point: owner_offset, x_k when flat, f_k written.
  const double owner2 = bytes_of(b.offset) + sizeof(kernel::Coefficients) + q;
  const double point2 = bytes_of(c.owner_offset) + q + x;
  const double n_b = static_cast<double>(b.n_bonds());
  return bond + ((owner1 + owner_mid + owner2) * c.n_owners() + point2 * c.n_points()) / n_b;
}

int bench_n() {
  const char* env = std::getenv("PDSHELL_BENCH_N");
  return env ? std::atoi(env) : 1000;
}

// formulation: the default (corrected) or "seed", for an A/B of the two in one run.
Built& model(const std::string& geometry, const std::string& formulation) {
  static std::unique_ptr<Built> built;
  static std::string which;
  if (!built || which != geometry + formulation) {
    built.reset();
    built = std::make_unique<Built>();
    which = geometry + formulation;
    const std::string n = std::to_string(bench_n());
    // Same size and spacing: a 1 m × 1 m plate, or a 1 m long cylindrical panel of radius 1 m
    // spanning 1 rad (arc length 1 m).
    const std::string geom =
        geometry == "plate"
            ? "{type: plate, length: 1.0, width: 1.0, nx: " + n + ", ny: " + n + "}"
            : "{type: cylinder_panel, radius: 1.0, angle: [0.0, 57.29577951308232], length: 1.0, "
              "n_axial: " + n + ", n_hoop: " + n + "}";
    const std::string clamp = geometry == "plate" ? "left" : "angle_min";
    const std::string yaml = "material: {E: 200.0e9, nu: 0.3, alpha: 1.0e-5}\nshell:\n  geometry: " +
                             geom + "\n  thickness: 0.01\n  clamped: [" + clamp + "]\n" +
                             (formulation.empty() ? "" : "model: {formulation: " + formulation + "}\n");
    built->rss_before = 1024.0 * proc_status_kb("VmRSS:");
    Case c = read_case_text(yaml, "bench.yaml");
    built->model = std::make_unique<ShellModel>(std::move(c.cloud), c.model);
    built->rss = 1024.0 * proc_status_kb("VmRSS:");
    built->hwm = 1024.0 * proc_status_kb("VmHWM:");
  }
  return *built;
}

void run(benchmark::State& state, const std::string& geometry,
         const std::string& formulation = "") {
  Built& b = model(geometry, formulation);
  ShellModel& m = *b.model;
  omp_set_num_threads(static_cast<int>(state.range(0)));
  std::vector<double> q(m.n_dofs()), f(m.n_dofs());
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1e-6, 1e-6);
  for (auto& v : q) v = U(rng);
  for (auto _ : state) {
    m.internal_forces(q.data(), f.data());
    benchmark::DoNotOptimize(f.data());
  }
  const double bonds = static_cast<double>(m.bonds().n_bonds());
  // One bond evaluation = one directed bond of one full internal-force evaluation (both passes).
  // The instruction set the kernel ran with, and "flat" where bond frames come from positions.
  state.SetLabel(std::string(kernel::isa()) +
                 (m.flat_frames() ? (m.planar() ? " planar" : " flat") : "") +
                 (m.uniform_coefficients() ? " uniform" : "") + (m.one_area() ? " one-area" : ""));
  state.counters["points"] = m.n_points();
  state.counters["bonds"] = bonds;
  state.counters["bond_evals/s"] =
      benchmark::Counter(bonds * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["stream_B/bond"] = streamed_bytes_per_bond(m);
  // The share of owners whose families read dilatation weights (Args::dil_owner).
  double dil = 0.0;
  for (std::uint8_t d : m.dilatation_owners()) dil += d;
  state.counters["dil_owners"] = dil / static_cast<double>(m.cloud().n_owners());
  // The shared family stores of ω and k_n, values per bond (ShellModel::weight_store_values).
  state.counters["store_values/bond"] =
      static_cast<double>(m.weight_store_values() + m.curvature_store_values()) / bonds;
  state.counters["model_B/bond"] = static_cast<double>(m.memory_bytes()) / bonds;
  // Model's resident memory: RSS after the build minus RSS before it (the process baseline).
  state.counters["rss_B/bond"] = (b.rss - b.rss_before) / bonds;
  state.counters["peak_B/bond"] = (b.hwm - b.rss_before) / bonds;
  omp_set_num_threads(omp_get_num_procs());
}

void BM_Plate(benchmark::State& state) { run(state, "plate"); }
void BM_Panel(benchmark::State& state) { run(state, "panel"); }
void BM_PlateSeed(benchmark::State& state) { run(state, "plate", "seed"); }
void BM_PanelSeed(benchmark::State& state) { run(state, "panel", "seed"); }
// The default without its dilatation weights (model.dilatation_correction: false): their cost.
void BM_PlateNoDilatation(benchmark::State& state) {
  run(state, "plate", "corrected, dilatation_correction: false");
}
void BM_PanelNoDilatation(benchmark::State& state) {
  run(state, "panel", "corrected, dilatation_correction: false");
}

// The shear correction's three passes (model.shear_correction) on top of the default.
void BM_PlateShear(benchmark::State& state) {
  run(state, "plate", "corrected, shear_correction: true, shear_stabilization: 0");
}
void BM_PanelShear(benchmark::State& state) {
  run(state, "panel", "corrected, shear_correction: true, shear_stabilization: 0");
}

}  // namespace

BENCHMARK(BM_Plate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlateSeed)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlateNoDilatation)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Panel)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PanelSeed)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PanelNoDilatation)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlateShear)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PanelShear)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
// Google Benchmark's main, with the executables' one environment hook (PDSHELL_KERNEL_ISA).
int main(int argc, char** argv) {
  if (const char* isa = std::getenv("PDSHELL_KERNEL_ISA")) pdshell::kernel::request_isa(isa);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
