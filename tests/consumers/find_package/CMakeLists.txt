# A C-only project using the CMake package (installed or build tree: foptsmc_DIR or
# CMAKE_PREFIX_PATH), linking both targets (tests/consumers/run.cmake).
cmake_minimum_required(VERSION 3.18)
project(consumer_find_package C)

find_package(foptsmc 0.1 CONFIG REQUIRED)
message(STATUS "consumer: foptsmc ${foptsmc_VERSION} from ${foptsmc_DIR}")
if(TARGET Eigen3::Eigen)
  message(FATAL_ERROR "the foptsmc package pulled in Eigen")
endif()

foreach(kind static shared)
  add_executable(consumer_${kind} ../consumer.c)
endforeach()
target_link_libraries(consumer_static PRIVATE foptsmc::foptsmc_static)
target_link_libraries(consumer_shared PRIVATE foptsmc::foptsmc)
