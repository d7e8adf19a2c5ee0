find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
# KDL-facing code is built without -march=native (Debian's KDL crashed with it).
# chain_bench.cpp: the chain dynamics against KDL (kdl_parser) and DART on the same URDF
# (issue 12); its peers come from cmake/robot_deps.cmake.
# chain_simulation_bench.cpp: a whole closed loop on the chain, robotune against KDL (issue 13).
add_executable(robotune_bench robotune_bench.cpp chain_bench.cpp chain_simulation_bench.cpp chain_gradient_bench.cpp)
target_include_directories(robotune_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(robotune_bench PRIVATE robotune::robotune robotune::fast_jet benchmark::benchmark ${orocos_kdl_LIBRARIES}
                      robotune_kdl_parser dart dart-utils-urdf)
target_compile_definitions(robotune_bench PRIVATE ROBOTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
