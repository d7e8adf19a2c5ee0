find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

# ROBOTUNE_TEST_EXECUTABLES: build and register only these test executables (a CMake list;
# empty: all of them). scripts/sanitize.sh uses it to keep CI's sanitizer build within its
# time (the numerical model-core tests are template-heavy and run in the plain build).
set(ROBOTUNE_TEST_EXECUTABLES "" CACHE STRING "Test executables to build (empty: all)")
function(robotune_test_selected name out)
  if(ROBOTUNE_TEST_EXECUTABLES AND NOT name IN_LIST ROBOTUNE_TEST_EXECUTABLES)
    set(${out} FALSE PARENT_SCOPE)
  else()
    set(${out} TRUE PARENT_SCOPE)
  endif()
endfunction()

# One executable per family keeps the build within two cores.
# robotune::fast_jet (Eigen's kernels forced inline) only where a test runs ceres::Jet closed
# loops itself (test_simulation, test_tuning): elsewhere it is compile time for nothing (the
# chain CLIK's tests compile in 118 s instead of 203 s without it).
set(_fast_jet_tests test_simulation test_tuning)
function(robotune_test name)
  robotune_test_selected(${name} selected)
  if(NOT selected)
    return()
  endif()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE robotune::robotune GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  if(name IN_LIST _fast_jet_tests)
    target_link_libraries(${name} PRIVATE robotune::fast_jet)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    ROBOTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROBOTUNE_CLI_PATH="$<TARGET_FILE:robotune_cli>")
  add_dependencies(${name} robotune_cli)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

robotune_test(test_model test_scara_model.cpp test_problem_file.cpp test_chain_dispatch.cpp test_scenario_set.cpp
              test_robot_mount.cpp)
# test_problem_file checks the private YAML reader too.
if(TARGET test_model)
  target_include_directories(test_model PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(test_model PRIVATE yaml-cpp)
endif()
robotune_test(test_trajectory test_trajectory.cpp test_orientation_path.cpp)
# The chain's CLIK and numerical IK: template-heavy (every joint count), apart from the rest.
robotune_test(test_chain_clik test_numerical_ik.cpp test_chain_clik.cpp)
robotune_test(test_cli test_cli_model.cpp test_cli_plan.cpp test_cli_simulate.cpp test_cli_tune.cpp test_cli_pipeline.cpp
              test_cli_report.cpp test_cli_bad_inputs.cpp test_cli_chain_run.cpp test_cli_chain_commands.cpp
              test_cli_chain_mount.cpp test_cli_chain_model.cpp test_cli_identify_log.cpp)
# The joint counts CMake configured, for a test that the library dispatches to exactly those.
if(TARGET test_cli)
  string(REPLACE ";" "," _configured_counts "${ROBOTUNE_CHAIN_JOINT_COUNTS}")
  target_compile_definitions(test_cli PRIVATE ROBOTUNE_CONFIGURED_CHAIN_JOINT_COUNTS="${_configured_counts}")
  # mpirun for the tests of bench on MPI ranks ("" in a build without MPI: they are skipped).
  if(ROBOTUNE_WITH_MPI)
    target_compile_definitions(test_cli PRIVATE ROBOTUNE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  else()
    target_compile_definitions(test_cli PRIVATE ROBOTUNE_MPIEXEC="")
  endif()
endif()

# KDL-facing code is built without -march=native (Debian's KDL crashed with it).
robotune_test(test_kdl test_kdl_oracle.cpp)
if(TARGET test_kdl)
  target_include_directories(test_kdl PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(test_kdl PRIVATE ${orocos_kdl_LIBRARIES})
endif()

# Install into a temporary prefix and build an outside project with find_package(robotune).
robotune_test_selected(install_and_find_package selected)
if(selected)
  add_test(NAME install_and_find_package
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600)
endif()

robotune_test(test_simulation test_simulation.cpp)
robotune_test(test_identification test_identification.cpp test_chain_identification.cpp
              test_consistent_identification.cpp test_joint_log.cpp test_excitation_design.cpp)
robotune_test(test_tuning test_tuning.cpp test_tuning_ranks.cpp test_chain_gradient.cpp test_population_methods.cpp)

# Report captions computed from each run's data (writes figures through gnuplot).
robotune_test(test_report test_report_captions.cpp)
# Issue 17: identification memory per sample, measured on CLI children.
robotune_test(test_identification_memory test_identification_memory.cpp)

# Issue 12: the URDF loader and the chain against Orocos KDL reading the same URDF through
# kdl_parser (target robotune_kdl_parser, cmake/robot_deps.cmake). KDL-facing code is built
# without -march=native (Debian's KDL crashed with it).
robotune_test(test_chain_kdl test_chain_kdl_urdf.cpp test_chain_kdl.cpp test_chain_kdl_dh.cpp)
# yaml-cpp: support/kdl_dh.hpp reads the DH tables itself, independently of the DH loader.
if(TARGET test_chain_kdl)
  target_link_libraries(test_chain_kdl PRIVATE robotune_kdl_parser yaml-cpp)
endif()

# ---- Issue 12, the model core (SerialChain, DH loader, regressor, base parameters) ----
robotune_test(test_serial_chain test_serial_chain.cpp test_serial_chain_identities.cpp
              test_serial_chain_dh.cpp test_serial_chain_regressor.cpp test_serial_chain_model.cpp
              test_serial_chain_aba.cpp)
# test_serial_chain_aba compares the articulated-body algorithm with KDL's ChainFdSolver_RNE.
if(TARGET test_serial_chain)
  target_link_libraries(test_serial_chain PRIVATE robotune_kdl_parser)
endif()

# Issue 17: one test per reliability class, through the CLI.
robotune_test(test_reliability test_reliability_cli.cpp)

# A name in ROBOTUNE_TEST_EXECUTABLES that is no test executable here is a mistake, not a
# request for fewer tests.
foreach(name IN LISTS ROBOTUNE_TEST_EXECUTABLES)
  if(NOT TARGET ${name} AND NOT name STREQUAL "install_and_find_package")
    message(FATAL_ERROR "ROBOTUNE_TEST_EXECUTABLES: '${name}' is not a test executable of tests/CMakeLists.txt")
  endif()
endforeach()
