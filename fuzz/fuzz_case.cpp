// libFuzzer target: the input bytes are a case file's YAML text, read by read_case_text (the
// whole of case.cpp: every section, geometry generation, loads, constraints, overrides none).
//
// Expected outcomes: a Case, or pdshell::Error (a user error with its message). A yaml-cpp
// exception (YAML::Exception: a conversion or a node yaml-cpp itself refused) is caught too, as
// the command line prints it; with PDSHELL_FUZZ_YAML_FATAL=1 in the environment it aborts
// instead, so such inputs are kept (they deserve a located pdshell::Error). Any other exception
// escapes and aborts: libFuzzer keeps the input as a crash.
//
// The memory limit is small (32 MB, about 10⁴ points) so that a case asking for a huge grid is
// refused from the estimate instead of allocated, and each run stays well under libFuzzer's
// timeout with the sanitizers (the full-size stiffened panel, 3.5·10⁴ points, took 12 s to
// read under ASan on a busy machine). Relative file names in a case (a mesh) resolve against the
// current folder: run the fuzzer from an empty temporary one (tools/fuzz.sh does).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <yaml-cpp/exceptions.h>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "io/case.hpp"
#include "run/case_build.hpp"

namespace {
bool yaml_fatal = false;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* v = std::getenv("PDSHELL_FUZZ_YAML_FATAL");
  yaml_fatal = v != nullptr && v[0] == '1';
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pdshell::set_memory_limit(32e6);
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const pdshell::Case c = pdshell::read_case_text(text, "fuzz.yaml", {});
    (void)c;
  } catch (const pdshell::Error&) {
    // a user error: expected
  } catch (const YAML::Exception& e) {
    if (yaml_fatal) {
      std::fprintf(stderr, "fuzz_case: yaml-cpp exception escaped read_case_text: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
