// A case built from its specs: the parts (geometry/parts.hpp), joined and numbered, the per-DOF
// loads and constraints, regions and temperatures (loads/loads.hpp), the probes' points.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "io/case.hpp"

namespace pdshell {

Case build_case(CaseSpec spec);
// read_case_spec then build_case.
Case read_case(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
Case read_case_text(const std::string& text, const std::string& file,
                    const std::vector<std::string>& overrides = {});

}  // namespace pdshell
