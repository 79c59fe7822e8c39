// Fragments of a broken shell: the connected components of its material points through intact
// bonds (fictitious points and the bonds to them do not count). Points of several parts at a
// joint are one point, so a stiffened structure is one fragment until its joint bonds break.
#pragma once
#include <vector>

#include "core/types.hpp"
#include "model/shell_model.hpp"

namespace pdshell {

struct Fragments {
  std::vector<Index> id;     // per point: its fragment (0, 1, … by first point), −1 fictitious
  std::vector<Index> sizes;  // points per fragment, largest first
  Index count() const { return static_cast<Index>(sizes.size()); }
  // Fragments of at least n points.
  Index at_least(Index n) const;
};

// The fragments of a model's current bond state (a serial model: a distributed one holds only
// its own families).
Fragments find_fragments(const ShellModel& model);

}  // namespace pdshell
