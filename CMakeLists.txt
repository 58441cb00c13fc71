cmake_minimum_required(VERSION 3.18)
project(foptsmc VERSION 0.1.0 LANGUAGES C CXX)

# Layout: generated/ (CasADi output, committed) + csrc/ (hand-written C++ with a C API).
# Targets:  foptsmc (shared, what Python's cffi loads)  foptsmc_static (for embedding)
#           C unit tests and the example program under ctest (FOPTSMC_BUILD_TESTS).

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(DEFINED SKBUILD)
  set(_tests_default OFF)
else()
  set(_tests_default ON)
endif()
option(FOPTSMC_BUILD_TESTS "Build the C tests and the example program" ${_tests_default})
option(FOPTSMC_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(FOPTSMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(FOPTSMC_SOURCES
  csrc/status.cpp
  csrc/workspace.cpp
  csrc/robot.cpp
  csrc/trajectory.cpp
  csrc/fractional.cpp
  csrc/params.cpp
  csrc/controller.cpp
  csrc/plant.cpp
  csrc/loop.cpp
  csrc/model.cpp
  csrc/bench.cpp
  csrc/realtime.cpp
  generated/fopgen.c
  generated/fopgen_robot_puma560.c)

add_library(foptsmc_objects OBJECT ${FOPTSMC_SOURCES})
target_include_directories(foptsmc_objects PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include
  ${CMAKE_CURRENT_SOURCE_DIR}/generated)
target_link_libraries(foptsmc_objects PUBLIC Eigen3::Eigen)
target_compile_definitions(foptsmc_objects PRIVATE FOPTSMC_VERSION="${PROJECT_VERSION}")
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}" FOPTSMC_FLAGS)
configure_file(csrc/build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated_build/foptsmc_build_info.h)
target_include_directories(foptsmc_objects PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated_build)
target_compile_options(foptsmc_objects PRIVATE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
# CasADi's output has unused parameters by design.
set_source_files_properties(generated/fopgen.c PROPERTIES COMPILE_OPTIONS "-w")

add_library(foptsmc SHARED $<TARGET_OBJECTS:foptsmc_objects>)
add_library(foptsmc_static STATIC $<TARGET_OBJECTS:foptsmc_objects>)
foreach(t foptsmc foptsmc_static)
  target_include_directories(${t} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include)
  target_link_libraries(${t} PUBLIC m)
endforeach()
set_target_properties(foptsmc_static PROPERTIES OUTPUT_NAME foptsmc)

if(DEFINED SKBUILD)
  # Inside the Python package: foptsmc/libfoptsmc.so and foptsmc/include/foptsmc.h,
  # found at run time with importlib.resources.  (No SONAME symlinks: wheels copy them.)
  install(TARGETS foptsmc LIBRARY DESTINATION foptsmc)
  install(FILES csrc/include/foptsmc.h DESTINATION foptsmc/include)
else()
  set_target_properties(foptsmc PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
  include(GNUInstallDirs)
  install(TARGETS foptsmc foptsmc_static
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES csrc/include/foptsmc.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()

if(FOPTSMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(csrc/tests)
  add_subdirectory(examples)
endif()
