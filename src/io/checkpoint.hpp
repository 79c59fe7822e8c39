// Binary checkpoints of explicit runs (solver/explicit.hpp ExplicitState): step, dt, time,
// external work, q, v, bond states, energy rows and output steps, in native byte order.
// Layout: "PDSHCKP1", then int64 n_dofs, n_bonds, step, n_energy, n_outputs; doubles dt, time,
// external_work, next_output_time; q[n_dofs], v[n_dofs]; uint8 intact[n_bonds]; n_energy rows of
// (int64 step, 4 doubles); int64 output_steps[n_outputs].
#pragma once
#include <filesystem>

#include "solver/explicit.hpp"

namespace pdshell {

// Written atomically (temporary name, then rename).
void write_checkpoint(const std::filesystem::path& path, const ExplicitState& state);
// Throws pdshell::Error(path, ...) for a file that is not a checkpoint, is truncated, or does not
// fit a model of n_dofs DOFs and n_bonds bonds.
ExplicitState read_checkpoint(const std::filesystem::path& path, std::int64_t n_dofs,
                              std::int64_t n_bonds);

}  // namespace pdshell
