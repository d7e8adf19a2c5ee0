find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
# KDL-facing code is built without -march=native (Debian's KDL crashed with it).
add_executable(robotune_bench robotune_bench.cpp)
target_include_directories(robotune_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(robotune_bench PRIVATE robotune::robotune robotune::fast_jet benchmark::benchmark ${orocos_kdl_LIBRARIES})
