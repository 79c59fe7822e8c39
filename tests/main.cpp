// The test runner: gtest's, with the executables' one environment hook (PDSHELL_KERNEL_ISA: the
// kernel_isa_* tests run the suite's kernel tests on the instruction sets the CPU would not pick).
#include <gtest/gtest.h>

#include <cstdlib>

#include "model/force_kernel.hpp"

int main(int argc, char** argv) {
  if (const char* isa = std::getenv("PDSHELL_KERNEL_ISA")) pdshell::kernel::request_isa(isa);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
