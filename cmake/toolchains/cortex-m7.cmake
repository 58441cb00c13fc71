# Cortex-M7 with the double-precision FPU (STM32H7 class; QEMU's mps2-an500):
#   cmake -S . -B build/m7 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/cortex-m7.cmake
# (docs/embedded.md).  newlib multilib thumb/v7e-m+dp/hard.
set(FOP_ARM_CPU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard")
set(FOPTSMC_QEMU_MACHINE mps2-an500 CACHE STRING "QEMU board of the emulated runs")
set(FOPTSMC_QEMU_CPU cortex-m7 CACHE STRING "QEMU CPU of the emulated runs")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
