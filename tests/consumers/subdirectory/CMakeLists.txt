# A C-only project embedding foptsmc with add_subdirectory (tests/consumers/run.cmake).
cmake_minimum_required(VERSION 3.18)
project(consumer_subdirectory C)

set(FOPTSMC_SOURCE_DIR "" CACHE PATH "The foptsmc source tree")
add_subdirectory(${FOPTSMC_SOURCE_DIR} foptsmc)

foreach(kind static shared)
  add_executable(consumer_${kind} ../consumer.c)
endforeach()
target_link_libraries(consumer_static PRIVATE foptsmc::foptsmc_static)
target_link_libraries(consumer_shared PRIVATE foptsmc::foptsmc)

# foptsmc as a subproject: no tests, no install rules, and no build type of its own.
foreach(v FOPTSMC_BUILD_TESTS FOPTSMC_INSTALL)
  if(${v})
    message(FATAL_ERROR "${v} is ON in a subproject")
  endif()
endforeach()
get_property(_cached CACHE CMAKE_BUILD_TYPE PROPERTY VALUE)
message(STATUS "consumer: CMAKE_BUILD_TYPE in the cache: '${_cached}'")
