#include "core/limits.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "core/error.hpp"

namespace pdshell {
namespace {

double g_limit = 0.0;

// Bytes per point and per bond, measured on a 300² plate (m = 3.015, 28 bonds per family) and
// a 600² one: the model (cloud, families, per-bond frames and coefficients, per-point state)
// about 3.1 kB per point; an implicit solve about 6.5 GB at 600² (assembled preconditioner and
// its Cholesky factor); an explicit or ADR run adds its state vectors.
constexpr double kModelPerPoint = 300.0, kModelPerBond = 100.0;
constexpr double kImplicitPerBond = 540.0, kImplicitPerPoint = 600.0;
constexpr double kDynamicPerPoint = 200.0;

std::string gb(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, bytes < 1e8 ? "%.2f" : "%.1f", bytes / 1e9);
  return buf;
}

}  // namespace

void set_memory_limit(double bytes) { g_limit = bytes > 0.0 ? bytes : 0.0; }

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? double(pages) * double(size) : 0.0;
}

double memory_limit() {
  if (g_limit > 0.0) return g_limit;
  const double phys = physical_memory_bytes();
  return phys > 0.0 ? phys : 1e18;
}

double MemoryEstimate::total(SolverMemory solver) const {
  switch (solver) {
    case SolverMemory::factorised: return model + implicit;
    case SolverMemory::vectors: return model + explicit_;
    case SolverMemory::none: break;
  }
  return model;
}

MemoryEstimate estimate_memory(std::int64_t n_points, std::int64_t n_bonds) {
  MemoryEstimate e;
  e.n_points = n_points;
  e.n_bonds = n_bonds;
  e.model = kModelPerPoint * double(n_points) + kModelPerBond * double(n_bonds);
  e.implicit = kImplicitPerPoint * double(n_points) + kImplicitPerBond * double(n_bonds);
  e.explicit_ = kDynamicPerPoint * double(n_points);
  return e;
}

std::int64_t estimate_bonds(double n_points, double horizon_factor) {
  const double per_point = std::max(1.0, 3.14159265358979 * horizon_factor * horizon_factor);
  const double n = std::min(n_points, 9e18);
  return static_cast<std::int64_t>(std::min(n * std::min(per_point, std::max(0.0, n - 1.0)), 9e18));
}

void check_memory(const std::string& where, const MemoryEstimate& est, SolverMemory memory,
                  const std::string& solver) {
  const double need = est.total(memory), limit = memory_limit();
  // Point indices are 32-bit: a model past 2^31 points cannot be numbered, whatever the memory.
  const bool too_many = est.n_points > std::int64_t{2147483647};
  if (need <= limit && !too_many) return;
  const bool machine = g_limit <= 0.0;
  throw Error(where, "the model needs about " + gb(need) + " GB (" + std::to_string(est.n_points) +
                         " points, about " + std::to_string(est.n_bonds) + " bonds" +
                         (solver.empty() ? "" : ", solver " + solver) + "), " +
                         (machine ? "this machine has " : "the limit is ") + gb(limit) +
                         " GB" + (too_many ? " (and more than 2^31 points)" : "") +
                         ": use a coarser grid or a smaller horizon, or raise the limit with "
                         "--max-memory GB");
}

}  // namespace pdshell
