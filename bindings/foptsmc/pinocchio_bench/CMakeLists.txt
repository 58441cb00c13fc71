# The side-by-side benchmark of `foptsmc bench` (bindings/foptsmc/bench_pinocchio.py):
# the generated code of one robot package, through a libfoptsmc, and -- when Pinocchio is
# found (e.g. the `pin` wheel's cmeel prefix in CMAKE_PREFIX_PATH) -- Pinocchio's rnea,
# crba + nonLinearEffects and aba on the same states, in one process.  Pinocchio is never
# required: without it the program times the generated code only (what the A/B comparison
# of two foptsmc builds needs, scripts/bench_ab_robot.sh).
#   cmake -S . -B build -DFOPTSMC_INCLUDE_DIR=<dir of foptsmc.h> -DFOPTSMC_LIBRARY=<libfoptsmc>
#         [-DCMAKE_PREFIX_PATH=<site-packages>/cmeel.prefix] [-DFOP_BENCH_PINOCCHIO=OFF]
cmake_minimum_required(VERSION 3.18)
project(fop_pin_bench LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(FOPTSMC_INCLUDE_DIR "" CACHE PATH "Folder holding foptsmc.h")
set(FOPTSMC_LIBRARY "" CACHE FILEPATH "The libfoptsmc to time (shared or static)")
option(FOP_BENCH_PINOCCHIO "Time Pinocchio too, if it is found" ON)
if(NOT EXISTS "${FOPTSMC_INCLUDE_DIR}/foptsmc.h" OR NOT EXISTS "${FOPTSMC_LIBRARY}")
  message(FATAL_ERROR "FOPTSMC_INCLUDE_DIR (with foptsmc.h) and FOPTSMC_LIBRARY are required")
endif()

add_executable(fop_pin_bench pin_bench.cpp)
target_include_directories(fop_pin_bench PRIVATE "${FOPTSMC_INCLUDE_DIR}")
target_link_libraries(fop_pin_bench PRIVATE "${FOPTSMC_LIBRARY}" ${CMAKE_DL_LIBS})
if(FOPTSMC_LIBRARY MATCHES "\\.a$")  # the static runtime is C++ and needs libm
  target_link_libraries(fop_pin_bench PRIVATE m)
endif()

# Pinocchio from the `pin` wheel (cmeel prefix in CMAKE_PREFIX_PATH, or PINOCCHIO_PREFIX):
# its own CMake package cannot be loaded (it requires urdfdom_headers, which the wheel does
# not ship), so the headers, libpinocchio_default (the wheel's explicit instantiations of
# the algorithms for double) and Boost.Serialization (Model::loadFromBinary) are found
# directly and the compile definitions are read from its exported targets file
# (BOOST_MPL_LIMIT_LIST_SIZE=30, ...).  Models come from Model::loadFromBinary: the
# wheel's URDF parser header needs the missing urdfdom headers too.
# The instruction-cache footprint of a closed loop, for valgrind's cache simulation.
add_executable(fop_icache_loop icache_loop.c)
target_include_directories(fop_icache_loop PRIVATE "${FOPTSMC_INCLUDE_DIR}")
target_link_libraries(fop_icache_loop PRIVATE "${FOPTSMC_LIBRARY}" ${CMAKE_DL_LIBS})
if(FOPTSMC_LIBRARY MATCHES "\\.a$")
  target_link_libraries(fop_icache_loop PRIVATE stdc++ m)
endif()

set(FOP_BENCH_WITH_PINOCCHIO OFF)
set(PINOCCHIO_PREFIX "" CACHE PATH "Prefix of a Pinocchio install (e.g. cmeel.prefix)")
if(FOP_BENCH_PINOCCHIO)
  find_path(FOP_PIN_INCLUDE pinocchio/algorithm/aba.hpp
            HINTS "${PINOCCHIO_PREFIX}/include" PATH_SUFFIXES include)
  find_library(FOP_PIN_LIBRARY pinocchio_default HINTS "${PINOCCHIO_PREFIX}/lib")
  find_library(FOP_PIN_SERIALIZATION boost_serialization HINTS "${PINOCCHIO_PREFIX}/lib")
  find_file(FOP_PIN_TARGETS pinocchioTargets.cmake
            HINTS "${PINOCCHIO_PREFIX}/lib/cmake/pinocchio" PATH_SUFFIXES lib/cmake/pinocchio)
  find_package(Eigen3 3.3 QUIET NO_MODULE)
  if(NOT TARGET Eigen3::Eigen)
    find_path(FOP_EIGEN_INCLUDE Eigen/Core PATH_SUFFIXES eigen3)
  endif()
  if(FOP_PIN_INCLUDE AND FOP_PIN_LIBRARY AND FOP_PIN_SERIALIZATION AND FOP_PIN_TARGETS
     AND (TARGET Eigen3::Eigen OR FOP_EIGEN_INCLUDE))
    file(STRINGS "${FOP_PIN_TARGETS}" _defs REGEX "INTERFACE_COMPILE_DEFINITIONS")
    set(_pin_defs "")
    foreach(_line IN LISTS _defs)
      string(REGEX REPLACE ".*INTERFACE_COMPILE_DEFINITIONS \"([^\"]*)\".*" "\\1" _list "${_line}")
      foreach(_d IN LISTS _list)
        # plain NAME or NAME=VALUE only (no generator expressions, no collision options)
        if(_d MATCHES "^(BOOST_[A-Z_]+(=[0-9]+)?|PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION)$")
          list(APPEND _pin_defs "${_d}")
        endif()
      endforeach()
    endforeach()
    list(REMOVE_DUPLICATES _pin_defs)
    get_filename_component(_pin_libdir "${FOP_PIN_LIBRARY}" DIRECTORY)
    target_include_directories(fop_pin_bench SYSTEM PRIVATE "${FOP_PIN_INCLUDE}")
    if(TARGET Eigen3::Eigen)
      target_link_libraries(fop_pin_bench PRIVATE Eigen3::Eigen)
    else()
      target_include_directories(fop_pin_bench SYSTEM PRIVATE "${FOP_EIGEN_INCLUDE}")
    endif()
    target_link_libraries(fop_pin_bench PRIVATE "${FOP_PIN_LIBRARY}" "${FOP_PIN_SERIALIZATION}")
    target_compile_definitions(fop_pin_bench PRIVATE FOP_WITH_PINOCCHIO=1 ${_pin_defs})
    set_target_properties(fop_pin_bench PROPERTIES BUILD_RPATH "${_pin_libdir}")
    set(FOP_BENCH_WITH_PINOCCHIO ON)
    message(STATUS "fop_pin_bench: Pinocchio in ${FOP_PIN_INCLUDE}; definitions ${_pin_defs}")
  else()
    message(STATUS "fop_pin_bench: Pinocchio not found, timing the generated code only")
  endif()
endif()
