# Cortex-M4F with the single-precision FPU (STM32F4 class; QEMU's mps2-an386): doubles are
# computed in software here, so this target is meant for -DFOPTSMC_REAL=float
#   cmake -S . -B build/m4f -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/cortex-m4f.cmake
# (docs/embedded.md).  newlib multilib thumb/v7e-m+fp/hard.
set(FOP_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(FOPTSMC_QEMU_MACHINE mps2-an386 CACHE STRING "QEMU board of the emulated runs")
set(FOPTSMC_QEMU_CPU cortex-m4 CACHE STRING "QEMU CPU of the emulated runs")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
