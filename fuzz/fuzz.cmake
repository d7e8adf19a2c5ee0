# libFuzzer targets (clang only): the problem-file, model-file, gains-file, CSV and robot (URDF, DH) loaders, built with the
# few library sources they need, instrumented for coverage, ASan and UBSan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ROBOTUNE_FUZZ needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
endif()
set(FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g -O1)
add_library(robotune_fuzz_io STATIC
  ${PROJECT_SOURCE_DIR}/src/io/yaml_reader.cpp
  ${PROJECT_SOURCE_DIR}/src/io/csv.cpp
  ${PROJECT_SOURCE_DIR}/src/io/atomic_file.cpp
  ${PROJECT_SOURCE_DIR}/src/io/input_file.cpp
  ${PROJECT_SOURCE_DIR}/src/io/model_file.cpp
  ${PROJECT_SOURCE_DIR}/src/io/chain_model_file.cpp
  ${PROJECT_SOURCE_DIR}/src/tuning/gain_space.cpp
  ${PROJECT_SOURCE_DIR}/src/tuning/chain_gain_space.cpp
  ${PROJECT_SOURCE_DIR}/src/tuning/gains_file.cpp
  ${PROJECT_SOURCE_DIR}/src/problem/load_problem.cpp
  ${PROJECT_SOURCE_DIR}/src/problem/scenario_set.cpp
  ${PROJECT_SOURCE_DIR}/src/trajectory/problem_path.cpp
  ${PROJECT_SOURCE_DIR}/src/trajectory/trapezoidal_profile.cpp
  ${PROJECT_SOURCE_DIR}/src/model/scara_inverse_kinematics.cpp
  ${PROJECT_SOURCE_DIR}/src/model/rigid_body_inertia.cpp
  ${PROJECT_SOURCE_DIR}/src/identification/data_log.cpp
  ${PROJECT_SOURCE_DIR}/src/identification/position_jumps.cpp
  ${PROJECT_SOURCE_DIR}/src/io/interrupt.cpp
  ${PROJECT_SOURCE_DIR}/src/robot/dh_loader.cpp
  ${PROJECT_SOURCE_DIR}/src/robot/urdf_loader.cpp
  ${PROJECT_SOURCE_DIR}/src/robot/urdf_motor_overrides.cpp
  ${SEED_CPP})
target_include_directories(robotune_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(robotune_fuzz_io PUBLIC Eigen3::Eigen yaml-cpp urdfdom::urdfdom_model)
target_compile_options(robotune_fuzz_io PUBLIC ${FUZZ_FLAGS})
foreach(target fuzz_problem fuzz_model fuzz_gains fuzz_csv fuzz_robot)
  add_executable(${target} ${PROJECT_SOURCE_DIR}/fuzz/${target}.cpp)
  target_link_libraries(${target} PRIVATE robotune_fuzz_io)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
