// pdshell: the command line. Thin: parse arguments, call the library (run/run.hpp).
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/error.hpp"
#include "core/limits.hpp"
#include "model/force_kernel.hpp"
#include "parallel/comm.hpp"
#include "run/run.hpp"
#ifdef PDSHELL_HAVE_PETSC
#include "solver/implicit_petsc.hpp"
#endif

#ifndef PDSHELL_VERSION
#define PDSHELL_VERSION "unknown"
#endif

using namespace pdshell;

int main(int argc, char** argv) {
  MpiSession mpi(argc, argv);
#ifdef PDSHELL_HAVE_PETSC
  PetscSession petsc;  // after MPI (PETSc uses its MPI_COMM_WORLD), ended before it
#endif
  const Comm world = Comm::world();
  const int rank = world.rank();
  set_log_rank(rank);
  CLI::App app{"pdshell: peridynamic shell solver (6-DOF ordinary state-based shells)"};
  app.set_version_flag("--version", "pdshell " PDSHELL_VERSION);
  app.require_subcommand(1);
  std::string file, outdir, restart;
  std::vector<std::string> sets;
  auto* run = app.add_subcommand("run", "solve a case and write results");
  run->add_option("case", file, "case file (YAML)")->required();
  run->add_option("-o,--output", outdir, "output folder (default: out/<case name>)");
  run->add_option("--set", sets, "override a case key: --set shell.thickness=0.01")
      ->expected(1, 1000);
  run->add_option("--restart", restart,
                  "continue an explicit run from a checkpoint (DIR/checkpoint.bin)");
  double max_memory_gb = 0.0;
  const char* mem_help = "refuse models that need more memory than this (GB; default: this machine's memory)";
  run->add_option("--max-memory", max_memory_gb, mem_help)->check(CLI::PositiveNumber);
  int threads = 0;
  const char* threads_help = "OpenMP threads (default: OMP_NUM_THREADS, else one per core)";
  run->add_option("--threads", threads, threads_help)->check(CLI::Range(1, 4096));
  auto* check = app.add_subcommand("check", "validate a case and print the model size");
  check->add_option("--threads", threads, threads_help)->check(CLI::Range(1, 4096));
  check->add_option("case", file, "case file (YAML)")->required();
  check->add_option("--set", sets, "override a case key")->expected(1, 1000);
  check->add_option("--max-memory", max_memory_gb, mem_help)->check(CLI::PositiveNumber);
  if (argc < 2) {  // a bare `pdshell`: what it can do
    std::cerr << app.help();
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "pdshell: error: " << e.what() << " (pdshell --help lists the commands and options)\n";
    return 2;
  }
  // Distributed: errors while reading and checking the case, and collective ones (after a
  // global reduction, Error::collective), are the same on every process (rank 0 reports them);
  // any other later one may concern one process only: it is reported with its rank and ends the
  // whole run.
  auto report = [&](const std::string& what, const char* msg, int code, bool collective) {
    if (!world.distributed() || in_setup() || collective) {
      if (rank == 0) std::cerr << "pdshell: " << what << ": " << msg << std::endl;
      return code;
    }
    std::cerr << "pdshell: " << what << " (rank " << rank << "): " << msg << std::endl;
    abort_run(code);
    return code;
  };
  if (max_memory_gb > 0.0) set_memory_limit(max_memory_gb * 1e9);
  // The one environment hook: a kernel instruction set forced (tests, benchmarks).
  if (const char* isa = std::getenv("PDSHELL_KERNEL_ISA")) kernel::request_isa(isa);
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
#endif
  try {
    if (run->parsed()) return run_case(file, outdir, sets, restart);
    if (check->parsed()) return rank == 0 ? check_case(file, sets) : 0;
  } catch (const pdshell::Error& e) {
    return report("error", error_message(e, file).c_str(), 2, e.is_collective());
  } catch (const std::exception& e) {
    return report("internal error", e.what(), 1, false);
  }
  return 0;
}
