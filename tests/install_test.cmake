# Installs the build into WORK_DIR/prefix, then configures, builds and runs the consumer
# project against it with find_package(robotune).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
# The exported target must carry the C++17 requirement and none of robotune's private
# performance settings (the EIGEN_STRONG_INLINE redefinition would change consumers' code).
file(GLOB targets ${WORK_DIR}/prefix/lib*/cmake/robotune/robotuneTargets.cmake)
file(READ "${targets}" exported)
string(FIND "${exported}" "set_target_properties(robotune::robotune PROPERTIES" at)
if(at EQUAL -1)
  message(FATAL_ERROR "no properties for robotune::robotune in ${targets}")
endif()
string(SUBSTRING "${exported}" ${at} -1 rest)
string(FIND "${rest}" "\n)" end)
string(SUBSTRING "${rest}" 0 ${end} properties)
if(NOT properties MATCHES "INTERFACE_COMPILE_FEATURES \"[^\"]*cxx_std_17")
  message(FATAL_ERROR "robotune::robotune does not export cxx_std_17:\n${properties}")
endif()
if(properties MATCHES "EIGEN_STRONG_INLINE|fast_jet")
  message(FATAL_ERROR "robotune::robotune passes its private inlining setting on:\n${properties}")
endif()
# yaml-cpp is a private dependency: no installed header may include it.
file(GLOB_RECURSE headers ${WORK_DIR}/prefix/include/robotune/*.hpp)
foreach(header ${headers})
  file(READ ${header} text)
  if(text MATCHES "#include <yaml-cpp/")
    message(FATAL_ERROR "an installed header includes yaml-cpp: ${header}")
  endif()
endforeach()
# No build type, standard or flags: the consumer sets nothing of its own.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "b33 = 40")
  message(FATAL_ERROR "the consumer failed (${rc}): ${out}")
endif()
message(STATUS "consumer says: ${out}")
