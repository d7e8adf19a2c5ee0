# Dependencies of the robot loaders (issue 12) and of their peers in tests and benchmarks.
# Included from the top-level CMakeLists.txt after the robotune target exists.
#
#   urdfdom     the URDF parser behind robotune::load_urdf (linked into robotune)
#   kdl_parser  URDF → KDL::Tree for the KDL oracle tests and benchmarks. Debian's
#               kdl_parserConfig.cmake and .pc need ROS tools and fail, so the library
#               and its headers are found directly.
#   DART        the second benchmark peer (components dart, utils-urdf).

find_package(urdfdom REQUIRED CONFIG)
target_link_libraries(robotune PRIVATE urdfdom::urdfdom_model)

find_library(ROBOTUNE_KDL_PARSER_LIBRARY kdl_parser)
find_path(ROBOTUNE_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
find_path(ROBOTUNE_TINYXML_INCLUDE_DIR tinyxml.h)
if(ROBOTUNE_KDL_PARSER_LIBRARY AND ROBOTUNE_KDL_PARSER_INCLUDE_DIR AND ROBOTUNE_TINYXML_INCLUDE_DIR)
  find_package(orocos_kdl REQUIRED)
  add_library(robotune_kdl_parser INTERFACE)
  target_include_directories(robotune_kdl_parser SYSTEM INTERFACE
    ${ROBOTUNE_KDL_PARSER_INCLUDE_DIR} ${ROBOTUNE_TINYXML_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(robotune_kdl_parser INTERFACE
    ${ROBOTUNE_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
else()
  message(FATAL_ERROR "kdl_parser not found (Debian: libkdl-parser-dev; scripts/setup.sh installs it)")
endif()

if(ROBOTUNE_BUILD_BENCHMARKS)
  find_package(DART 6 REQUIRED CONFIG COMPONENTS utils-urdf)
endif()
