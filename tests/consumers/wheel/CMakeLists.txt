# A C-only project built against a pip-installed foptsmc (the CMake package inside the
# wheel): cmake -S . -B b -DCMAKE_PREFIX_PATH="$(foptsmc c-config cmake-prefix)".
# Run by scripts/wheel_smoke.sh.
cmake_minimum_required(VERSION 3.18)
project(consumer_wheel C)
find_package(foptsmc 0.1 CONFIG REQUIRED)
message(STATUS "consumer: foptsmc ${foptsmc_VERSION} from ${foptsmc_DIR}")
add_executable(consumer_shared ../consumer.c)
target_link_libraries(consumer_shared PRIVATE foptsmc::foptsmc)
