add_executable(pdshell main.cpp ${PROJECT_SOURCE_DIR}/src/run/run.cpp)
target_link_libraries(pdshell PRIVATE pdshell_lib)
target_compile_options(pdshell PRIVATE -Wall -Wextra)

if(PDSHELL_ENABLE_MPI)
  # run.cpp dispatches to the PETSc solver where the executable has it: built per executable.
  add_executable(pdshell_mpi main.cpp ${PROJECT_SOURCE_DIR}/src/run/run.cpp
                 ${PROJECT_SOURCE_DIR}/src/parallel/comm.cpp)
  target_compile_definitions(pdshell_mpi PRIVATE PDSHELL_HAVE_MPI)
  target_link_libraries(pdshell_mpi PRIVATE pdshell_lib MPI::MPI_CXX)
  target_compile_options(pdshell_mpi PRIVATE -Wall -Wextra)
  # Implicit solves on several processes (solver/implicit_petsc.hpp), when PETSc was found.
  if(PETSC_FOUND)
    target_sources(pdshell_mpi PRIVATE ${PROJECT_SOURCE_DIR}/src/solver/implicit_petsc.cpp)
    target_compile_definitions(pdshell_mpi PRIVATE PDSHELL_HAVE_PETSC)
    target_link_libraries(pdshell_mpi PRIVATE PkgConfig::PETSC)
  endif()
endif()
