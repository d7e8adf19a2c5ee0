cmake_minimum_required(VERSION 3.16)
project(robotune_consumer LANGUAGES CXX)
# Sets no standard, flags or definitions of its own: robotune::robotune carries what it needs.
find_package(robotune REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE robotune::robotune)
