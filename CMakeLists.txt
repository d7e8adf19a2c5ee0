cmake_minimum_required(VERSION 3.16)
project(robotune VERSION 0.1.0 LANGUAGES CXX)

option(ROBOTUNE_BUILD_TESTS "Build the test suite" ON)
option(ROBOTUNE_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(ROBOTUNE_BUILD_EXAMPLES "Build the examples" ON)
option(ROBOTUNE_WITH_IPOPT "Build the Ipopt tuning backend" ON)
option(ROBOTUNE_WITH_NLOPT "Build the NLopt tuning backends" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
if(ROBOTUNE_WITH_NLOPT)
  find_package(NLopt REQUIRED)
endif()
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
if(ROBOTUNE_WITH_IPOPT)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
endif()
# MPI spreads `robotune bench` over the ranks of mpirun or srun (the CLI only: the library
# does not use it). On when MPI is found (scripts/setup.sh installs Open MPI).
find_package(MPI COMPONENTS CXX QUIET)
option(ROBOTUNE_WITH_MPI "Spread robotune bench over MPI ranks" ${MPI_CXX_FOUND})
if(ROBOTUNE_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "ROBOTUNE_WITH_MPI is on but no MPI was found: install libopenmpi-dev and openmpi-bin "
                      "(scripts/setup.sh), or configure with -DROBOTUNE_WITH_MPI=OFF")
endif()
# pagmo2's population methods (pagmo_cmaes, pagmo_xnes, pagmo_sade, pagmo_pso_gen) beside
# NLopt's; on when pagmo2 is found (scripts/setup.sh installs libpagmo-dev). Its headers
# (Boost) are included by one translation unit only, src/tuning/pagmo_box_minimizer.cpp.
find_package(Pagmo QUIET)
option(ROBOTUNE_WITH_PAGMO "Build the pagmo2 tuning backends" ${Pagmo_FOUND})
if(ROBOTUNE_WITH_PAGMO AND NOT Pagmo_FOUND)
  message(FATAL_ERROR "ROBOTUNE_WITH_PAGMO is on but pagmo2 was not found: install libpagmo-dev "
                      "(scripts/setup.sh), or configure with -DROBOTUNE_WITH_PAGMO=OFF")
endif()

set(ROBOTUNE_WARNINGS -Wall -Wextra -Wpedantic)

# The embedded seed problem: problems/scara_seed.yaml compiled into the library.
set(SEED_YAML ${CMAKE_CURRENT_SOURCE_DIR}/problems/scara_seed.yaml)
set(SEED_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/seed_problem.cpp)
add_custom_command(
  OUTPUT ${SEED_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${SEED_YAML} -DOUTPUT=${SEED_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${SEED_YAML} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the seed problem")

file(GLOB_RECURSE ROBOTUNE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER ROBOTUNE_SOURCES EXCLUDE REGEX "/src/cli/")
# Optional backends live in leaf files, compiled only when their option is on.
if(NOT ROBOTUNE_WITH_IPOPT)
  list(FILTER ROBOTUNE_SOURCES EXCLUDE REGEX "/src/tuning/ipopt_(optimizer|box_minimizer).cpp$")
endif()
if(NOT ROBOTUNE_WITH_NLOPT)
  list(FILTER ROBOTUNE_SOURCES EXCLUDE REGEX "/src/tuning/nlopt_optimizer.cpp$")
endif()
if(NOT ROBOTUNE_WITH_PAGMO)
  list(FILTER ROBOTUNE_SOURCES EXCLUDE REGEX "/src/tuning/pagmo_box_minimizer.cpp$")
endif()
# The main job on a robot file is instantiated per joint count (src/pipeline/chain_job_*.cpp,
# the bulk of the library's compile time): 1 to 8 by default, up to 12 when listed here. A
# build for fewer counts is faster; a robot of a count not built is then an error naming this
# setting. CI's sanitizer build lists the counts its tests run.
set(_default_counts 1 2 3 4 5 6 7 8)
# A build folder configured before with the default of its time (1 to 7 until 8 joints were
# built by default; later defaults are recorded below) follows the new default; a list the
# user set stays. (ROBOTUNE_FORCE_INLINE is cached below: a folder configured before.)
if(DEFINED CACHE{ROBOTUNE_CHAIN_JOINT_COUNTS} AND DEFINED CACHE{ROBOTUNE_FORCE_INLINE})
  if(DEFINED CACHE{ROBOTUNE_CHAIN_JOINT_COUNTS_DEFAULT})
    set(_earlier_default "${ROBOTUNE_CHAIN_JOINT_COUNTS_DEFAULT}")
  else()
    set(_earlier_default "1;2;3;4;5;6;7")
  endif()
  if(ROBOTUNE_CHAIN_JOINT_COUNTS STREQUAL _earlier_default AND NOT _earlier_default STREQUAL "${_default_counts}")
    message(STATUS "ROBOTUNE_CHAIN_JOINT_COUNTS: the earlier default ${_earlier_default} becomes the new default ${_default_counts}")
    set(ROBOTUNE_CHAIN_JOINT_COUNTS "${_default_counts}" CACHE STRING
        "Joint counts (1 to 12) the pipeline on robot files is built for" FORCE)
  endif()
endif()
set(ROBOTUNE_CHAIN_JOINT_COUNTS_DEFAULT "${_default_counts}" CACHE INTERNAL "the default of ROBOTUNE_CHAIN_JOINT_COUNTS")
set(ROBOTUNE_CHAIN_JOINT_COUNTS "${_default_counts}" CACHE STRING
    "Joint counts (1 to 12) the pipeline on robot files is built for")
set(_all_counts 1 2 3 4 5 6 7 8 9 10 11 12)
if(NOT ROBOTUNE_CHAIN_JOINT_COUNTS)
  message(FATAL_ERROR "ROBOTUNE_CHAIN_JOINT_COUNTS is empty: list at least one joint count from 1 to 12")
endif()
foreach(n IN LISTS ROBOTUNE_CHAIN_JOINT_COUNTS)
  if(NOT n IN_LIST _all_counts)
    message(FATAL_ERROR "ROBOTUNE_CHAIN_JOINT_COUNTS: '${n}' is not a joint count from 1 to 12")
  endif()
endforeach()
if(NOT ROBOTUNE_CHAIN_JOINT_COUNTS STREQUAL "${_default_counts}")
  list(REMOVE_DUPLICATES ROBOTUNE_CHAIN_JOINT_COUNTS)
  set(_job_defs ROBOTUNE_CHAIN_JOB_SUBSET=1)
  foreach(n IN LISTS ROBOTUNE_CHAIN_JOINT_COUNTS)
    list(APPEND _job_defs ROBOTUNE_CHAIN_JOB_${n}=1)
  endforeach()
  file(GLOB _job_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/pipeline/chain_job_*.cpp)
  set_property(SOURCE ${_job_sources} ${CMAKE_CURRENT_SOURCE_DIR}/src/pipeline/chain_pipeline.cpp
               APPEND PROPERTY COMPILE_DEFINITIONS ${_job_defs})
endif()
# robotune/config.hpp tells code using the library which backends it has.
configure_file(cmake/config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/include/robotune/config.hpp @ONLY)
add_library(robotune ${ROBOTUNE_SOURCES} ${SEED_CPP})
add_library(robotune::robotune ALIAS robotune)
target_compile_features(robotune PUBLIC cxx_std_17)
target_include_directories(robotune PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Private headers (the YAML reader) stay out of the installed interface.
target_include_directories(robotune PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(robotune
  PUBLIC Eigen3::Eigen Ceres::ceres
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
if(ROBOTUNE_WITH_NLOPT)
  target_link_libraries(robotune PRIVATE NLopt::nlopt)
endif()
if(ROBOTUNE_WITH_IPOPT)
  target_link_libraries(robotune PRIVATE PkgConfig::IPOPT)
endif()
if(ROBOTUNE_WITH_PAGMO)
  target_link_libraries(robotune PRIVATE Pagmo::pagmo)
endif()
target_compile_options(robotune PRIVATE ${ROBOTUNE_WARNINGS})
# Eigen leaves its small kernels to GCC's inliner, which gives up on the expressions of
# ceres::Jet; forcing them inline makes a Jet<double, 10> simulation 7x faster (see
# BENCHMARKS.md). It redefines an Eigen macro, so it is private to robotune's own targets;
# code that instantiates robotune's Jet templates itself can opt in by linking
# robotune::fast_jet.
option(ROBOTUNE_FORCE_INLINE "Force Eigen's kernels inline (fast ceres::Jet)" ON)
add_library(robotune_fast_jet INTERFACE)
add_library(robotune::fast_jet ALIAS robotune_fast_jet)
set_target_properties(robotune_fast_jet PROPERTIES EXPORT_NAME fast_jet)
if(ROBOTUNE_FORCE_INLINE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_definitions(robotune_fast_jet INTERFACE
    "EIGEN_STRONG_INLINE=__attribute__((always_inline)) inline")
endif()
target_link_libraries(robotune PRIVATE $<BUILD_INTERFACE:robotune_fast_jet>)
include(cmake/robot_deps.cmake)  # urdfdom (robot loaders), kdl_parser and DART (peers)

file(GLOB ROBOTUNE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(robotune_cli ${ROBOTUNE_CLI_SOURCES})
set_target_properties(robotune_cli PROPERTIES OUTPUT_NAME robotune)
target_link_libraries(robotune_cli PRIVATE robotune robotune_fast_jet CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
target_include_directories(robotune_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(robotune_cli PRIVATE ${ROBOTUNE_WARNINGS})
if(ROBOTUNE_WITH_MPI)
  target_link_libraries(robotune_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(robotune_cli PRIVATE ROBOTUNE_WITH_MPI=1)
else()
  target_compile_definitions(robotune_cli PRIVATE ROBOTUNE_WITH_MPI=0)
endif()
# Where `robotune bench` finds its suite when ./problems does not exist.
target_compile_definitions(robotune_cli PRIVATE
  ROBOTUNE_INSTALLED_PROBLEMS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/robotune/problems"
  ROBOTUNE_SOURCE_PROBLEMS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/problems")

# Installation and the exported CMake package.
include(CMakePackageConfigHelpers)
install(TARGETS robotune robotune_fast_jet robotune_cli EXPORT robotuneTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/robotune DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/include/robotune/config.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/robotune)
install(DIRECTORY problems/ DESTINATION ${CMAKE_INSTALL_DATADIR}/robotune/problems
  FILES_MATCHING PATTERN "*.yaml")
# The robot files, beside the problems: a problem's `robot: file: ../robots/…` resolves there.
install(DIRECTORY robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/robotune/robots
  FILES_MATCHING PATTERN "*.urdf" PATTERN "*.yaml")
install(EXPORT robotuneTargets NAMESPACE robotune::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/robotune)
configure_package_config_file(cmake/robotuneConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/robotuneConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/robotune)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/robotuneConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/robotuneConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/robotuneConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/robotune)

option(ROBOTUNE_FUZZ "Build only the libFuzzer targets (clang)" OFF)
if(ROBOTUNE_FUZZ)
  include(fuzz/fuzz.cmake)
  return()
endif()

if(ROBOTUNE_BUILD_TESTS)
  enable_testing()
endif()
if(ROBOTUNE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ROBOTUNE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ROBOTUNE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
