// Binary checkpoints of explicit runs (solver/explicit.hpp ExplicitState), in native byte order.
// Layout: "PDSHCKP4"; uint32 n_fp, then n_fp fingerprint entries (char name[16], uint32 crc);
// int64 n_dofs, n_bonds, step, n_energy, n_outputs; doubles dt, time, external_work,
// next_output_time; q[n_dofs], v[n_dofs]; uint8 intact[n_bonds]; n_energy rows of (int64 step,
// 5 doubles, int64 n_r, n_r doubles: the supports' reactions); int64 output_steps[n_outputs]; and last a uint32 CRC-32 (zlib) of every byte before
// it. A file whose checksum does not match is refused as corrupt; one whose fingerprint differs
// from the case's is refused, naming what differs.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "solver/explicit.hpp"

namespace pdshell {

struct Case;

// What determines a model's DOFs, bonds, masses and forces, as named CRC-32s: "geometry" (points,
// areas, frames, fictitious layers, mirrored partners, spacings and horizons), "thickness",
// "material" (the table and each point's), "model" (model options, cracks), "loads" (forces,
// fixed and prescribed DOFs, temperatures, load and temperature histories, contact planes).
using Fingerprint = std::vector<std::pair<std::string, std::uint32_t>>;
Fingerprint case_fingerprint(const Case& c);

// Written atomically (temporary name, then rename).
void write_checkpoint(const std::filesystem::path& path, const ExplicitState& state,
                      const Fingerprint& fingerprint = {});
// Throws pdshell::Error(path, ...) for a file that is not a checkpoint, is truncated or corrupt
// (checksum), does not fit a model of n_dofs DOFs and n_bonds bonds, or was written for a model
// with another fingerprint (an empty `fingerprint` skips that comparison).
ExplicitState read_checkpoint(const std::filesystem::path& path, std::int64_t n_dofs,
                              std::int64_t n_bonds, const Fingerprint& fingerprint = {});

}  // namespace pdshell
