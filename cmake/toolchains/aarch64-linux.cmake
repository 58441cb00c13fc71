# aarch64 Linux (Debian's gcc-aarch64-linux-gnu), statically linked so that qemu-aarch64
# runs the C tests without an aarch64 sysroot:
#   cmake -S . -B build/aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux.cmake \
#         -DFOPTSMC_BUILD_TESTS=ON && cmake --build build/aarch64 && ctest --test-dir build/aarch64
# (ctest runs each test through CMAKE_CROSSCOMPILING_EMULATOR).  The full library (loops,
# real-time runner, benchmarks), as on the host.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")
# No fused multiply-add contraction (aarch64 has FMA; the host's x86-64 build has none).
set(CMAKE_C_FLAGS_INIT "-ffp-contract=off")
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off")
find_program(FOPTSMC_QEMU_AARCH64 qemu-aarch64)
if(FOPTSMC_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${FOPTSMC_QEMU_AARCH64})
endif()
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
