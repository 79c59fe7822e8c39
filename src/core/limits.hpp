// Model-size limits, checked before anything large is allocated: a case whose model would need
// more memory than the limit is refused with the estimate ("needs about N GB, the limit is M GB").
#pragma once
#include <cstdint>
#include <string>

namespace pdshell {

// The most memory (bytes) one model may need. 0 (the default): this machine's physical memory
// (sysconf), less nothing. The command line's --max-memory GB sets it; the fuzz targets set a
// small one.
void set_memory_limit(double bytes);
double memory_limit();           // bytes: the limit in force
double physical_memory_bytes();  // this machine's, 0 if unknown

// What a solver allocates besides the model: nothing, state vectors (ADR, explicit), or an
// assembled and factorised stiffness (implicit, quasi-static).
enum class SolverMemory { none, vectors, factorised };

// What a model of n_points points (fictitious included) and n_bonds bonds needs, in bytes: the
// point cloud, families and model (`model`), and each solver's extra (`implicit`: assembled
// preconditioner and Cholesky factor; `explicit_`: state vectors).
struct MemoryEstimate {
  std::int64_t n_points = 0;
  std::int64_t n_bonds = 0;
  double model = 0.0;
  double implicit = 0.0;
  double explicit_ = 0.0;
  double total(SolverMemory solver) const;  // model + the solver's extra
};
MemoryEstimate estimate_memory(std::int64_t n_points, std::int64_t n_bonds);
// The bonds of n points before the families are built: π m² per point (a regular lattice's
// family at horizon factor m), at most n − 1, capped in range of an int64.
std::int64_t estimate_bonds(double n_points, double horizon_factor);

// Throws pdshell::Error(where, "the model needs about N GB (...), the limit is M GB ...") when
// est.total(memory) exceeds memory_limit(); `solver` names the solver in the message ("": none).
void check_memory(const std::string& where, const MemoryEstimate& est, SolverMemory memory,
                  const std::string& solver);

}  // namespace pdshell
