cmake_minimum_required(VERSION 3.20)
project(pdshell VERSION 0.1 LANGUAGES CXX)

option(PDSHELL_ENABLE_TESTS "Build the unit tests" ON)
option(PDSHELL_ENABLE_BENCH "Build the benchmarks" ON)
# Also build app/pdshell_mpi, the distributed pdshell (docs/cluster.md); app/pdshell stays serial.
option(PDSHELL_ENABLE_MPI "Build pdshell_mpi (needs MPI: Debian libopenmpi-dev)" OFF)
# With MPI: implicit solves on several processes through PETSc (Debian libpetsc-real-dev), when
# pkg-config finds it.
option(PDSHELL_ENABLE_PETSC "pdshell_mpi: distributed implicit solves through PETSc, if found" ON)
# libFuzzer targets fuzz/fuzz_case and fuzz/fuzz_gmsh (needs clang++: configure a build folder of
# its own with -DCMAKE_CXX_COMPILER=clang++; tools/fuzz.sh does).
option(PDSHELL_ENABLE_FUZZ "Build the libFuzzer targets in fuzz/ (clang++ only)" OFF)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenMP REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
if(PDSHELL_ENABLE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  # PETSc (Debian libpetsc-real-dev) for implicit solves on several processes; optional: without
  # it pdshell_mpi refuses them.
  if(PDSHELL_ENABLE_PETSC)
    pkg_check_modules(PETSC QUIET IMPORTED_TARGET PETSc)
  else()
    set(PETSC_FOUND FALSE)
  endif()
  if(PETSC_FOUND)
    message(STATUS "pdshell_mpi: PETSc ${PETSC_VERSION} (distributed implicit solves)")
  else()
    message(STATUS "pdshell_mpi: PETSc not found; implicit solves on several processes refused")
  endif()
endif()
find_library(CHOLMOD_LIB cholmod REQUIRED)
find_path(CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse REQUIRED)

add_library(pdshell_lib STATIC
  src/core/limits.cpp
  src/core/yaml_map.cpp
  src/points/point_cloud.cpp
  src/points/joints.cpp
  src/geometry/surface.cpp
  src/geometry/gmsh.cpp
  src/geometry/shapes.cpp
  src/geometry/parts.cpp
  src/io/gmsh_reader.cpp
  src/family/bonds.cpp
  src/model/shell_model.cpp
  src/model/shear_correction.cpp
  src/model/model_options.cpp
  src/model/resultants.cpp
  src/model/force_kernel.cpp
  src/model/stiffness.cpp
  src/model/damage.cpp
  src/model/fragments.cpp
  src/solver/solver_kind.cpp
  src/solver/settings.cpp
  src/solver/static_problem.cpp
  src/solver/edge_loads.cpp
  src/solver/reactions.cpp
  src/solver/adr.cpp
  src/solver/implicit.cpp
  src/solver/quasi_static.cpp
  src/solver/explicit.cpp
  src/loads/selection.cpp
  src/loads/loads.cpp
  src/io/atomic_file.cpp
  src/io/csv.cpp
  src/io/vtu.cpp
  src/io/case.cpp
  src/io/output.cpp
  src/io/output_set.cpp
  src/io/checkpoint.cpp
  src/parallel/partition.cpp
  src/run/problem.cpp
  src/run/case_build.cpp
)
target_compile_features(pdshell_lib PUBLIC cxx_std_20)
target_include_directories(pdshell_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CHOLMOD_INCLUDE})
target_compile_options(pdshell_lib PRIVATE -Wall -Wextra)
target_compile_definitions(pdshell_lib PRIVATE PDSHELL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(pdshell_lib PUBLIC PDSHELL_VERSION="${PROJECT_VERSION}")
target_link_libraries(pdshell_lib PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt ZLIB::ZLIB OpenMP::OpenMP_CXX
                      PkgConfig::MUPARSER ${CHOLMOD_LIB} pdshell_comm)
# The one translation unit that talks to MPI: here its one-process version. pdshell_mpi compiles
# it again with MPI into the executable itself, whose definitions then take precedence over this
# archive's (an archive member is only pulled in for symbols still undefined).
add_library(pdshell_comm STATIC src/parallel/comm.cpp)
target_compile_features(pdshell_comm PUBLIC cxx_std_20)
target_include_directories(pdshell_comm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(pdshell_comm PRIVATE -Wall -Wextra)

add_subdirectory(app)

if(PDSHELL_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PDSHELL_ENABLE_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
if(PDSHELL_ENABLE_FUZZ)
  add_subdirectory(fuzz)
endif()
