find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(pdshell_tests
  test_io.cpp
  test_model.cpp
  test_input.cpp
  test_solvers.cpp
  test_fea_reference.cpp
  test_curved.cpp
  test_gmsh.cpp
  test_joints.cpp
  test_damage.cpp
  test_t_joint_fea.cpp
  test_explicit.cpp
  test_fracture.cpp
  test_dynamics.cpp
)
target_link_libraries(pdshell_tests PRIVATE pdshell_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(pdshell_tests PRIVATE PDSHELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(pdshell_tests DISCOVERY_TIMEOUT 60)

add_test(NAME cli_errors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_errors.sh $<TARGET_FILE:pdshell>)
add_test(NAME cli_restart COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_restart.sh $<TARGET_FILE:pdshell>)

# Every example runs at coarse resolution (STYLE.md "Examples").
add_test(NAME example_01_flat_shell
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/01_flat_shell/case.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex01 --set shell.geometry.nx=20 shell.geometry.ny=20)
add_test(NAME example_01_flat_shell_thin
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/01_flat_shell/thin.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex01thin --set shell.geometry.nx=20 shell.geometry.ny=20)
add_test(NAME example_02_curved_panel
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/02_curved_panel/case.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex02 --set shell.geometry.n_axial=30 shell.geometry.n_hoop=30)
add_test(NAME example_02_curved_panel_r1
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/02_curved_panel/r1.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex02r1 --set shell.geometry.n_axial=30 shell.geometry.n_hoop=10)
add_test(NAME example_02_scordelis_lo
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/02_scordelis_lo/case.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex02sl --set shell.geometry.n_axial=23 shell.geometry.n_hoop=16)
add_test(NAME example_03b_t_joint
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/03b_t_joint/case.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex03b --set parts.0.geometry.nx=25 parts.0.geometry.ny=11
              parts.1.geometry.nx=25 parts.1.geometry.ny=5)
add_test(NAME example_03_stiffened_panel
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/03_stiffened_panel/case.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex03
          --set parts.0.geometry.n_axial=30 parts.0.geometry.n_hoop=30
                parts.1.geometry.nx=30 parts.2.geometry.nx=30 parts.3.geometry.nx=30
                parts.4.geometry.nx=30 parts.1.geometry.ny=3 parts.2.geometry.ny=3
                parts.3.geometry.ny=3 parts.4.geometry.ny=3)
add_test(NAME example_04_double_torsion
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/04_double_torsion/case.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex04 --set shell.geometry.nx=30 shell.geometry.ny=90
          solver.steps=100 output.plots=false)
add_test(NAME example_05_precracked_plate_90
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/05_precracked_plate/case.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex05 --set shell.geometry.spacing=0.016 output.plots=false)
add_test(NAME example_05_precracked_plate_45
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/05_precracked_plate/case_45.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex05_45 --set shell.geometry.spacing=0.016
          solver.steps=30)
add_test(NAME example_06_glass_cup
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/06_glass_cup/case.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex06 --set shell.geometry.n_phi=60 shell.geometry.n_t=14
              solver.dt=4.0e-8 solver.end_time=1.0e-6 output.snapshots=[1.0e-6])
add_test(NAME example_07_dropped_egg
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/07_dropped_egg/case.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex07 --set shell.geometry.ns=48 shell.geometry.nt=24
              solver.dt=2.0e-8 solver.end_time=2.0e-6 output.snapshots=[2.0e-6])
add_test(NAME example_04_double_torsion_seed_scheme
  COMMAND pdshell run ${PROJECT_SOURCE_DIR}/examples/04_double_torsion/seed_scheme.yaml
          -o ${CMAKE_CURRENT_BINARY_DIR}/ex04seed --set shell.geometry.nx=30 shell.geometry.ny=90
          solver.steps=400 output.plots=false)
