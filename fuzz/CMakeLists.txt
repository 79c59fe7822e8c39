# libFuzzer targets (PDSHELL_ENABLE_FUZZ=ON, clang++ only; tools/fuzz.sh configures build-fuzz/,
# builds them and runs each for a while):
#   fuzz_case  bytes -> YAML case text -> pdshell::read_case_text
#   fuzz_gmsh  bytes -> a .msh file    -> pdshell::read_gmsh, then add_gmsh_part / add_gmsh_nodes
# The library is compiled with the same sanitizers (address, undefined; UB is fatal so that
# libFuzzer records it as a crash) and libFuzzer's coverage instrumentation; the fuzzer's main
# comes from -fsanitize=fuzzer at the link of the targets only.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PDSHELL_ENABLE_FUZZ needs clang++ (libFuzzer): configure a build folder of "
                      "its own with -DCMAKE_CXX_COMPILER=clang++ (tools/fuzz.sh does)")
endif()

set(PDSHELL_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
# Every target of the project (pdshell_lib, pdshell_comm, and app/pdshell, which is configured
# anyway) is instrumented, and everything that links the library links the sanitizer runtimes.
foreach(t pdshell_lib pdshell_comm)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link ${PDSHELL_FUZZ_SANITIZE})
  target_link_options(${t} INTERFACE ${PDSHELL_FUZZ_SANITIZE})
endforeach()

# (The force kernel's x86 SIMD variants are GCC-only, __builtin_shuffle: under clang
# src/model/force_kernel.cpp compiles its portable baseline kernel only.)

function(pdshell_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pdshell_lib)
  target_compile_options(${name} PRIVATE -Wall -Wextra -fsanitize=fuzzer ${PDSHELL_FUZZ_SANITIZE})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${PDSHELL_FUZZ_SANITIZE})
endfunction()

pdshell_fuzz_target(fuzz_case)
pdshell_fuzz_target(fuzz_gmsh)
