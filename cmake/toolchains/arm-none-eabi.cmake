# Shared part of the bare-metal Arm toolchain files (cortex-m7.cmake, cortex-m4f.cmake):
# Debian's gcc-arm-none-eabi 12.2 with newlib and its C++ library
# (scripts/setup_embedded.sh installs them).  Not a toolchain file on its own.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar CACHE FILEPATH "")
set(CMAKE_RANLIB arm-none-eabi-ranlib CACHE FILEPATH "")
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")
# try_compile cannot link a bare-metal program without a start-up file and a linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
# -ffp-contract=off: no fused multiply-add (the FPU has one; the host's baseline x86-64 build
# has none), so that the target computes the host's operations in the host's order and
# rounding (docs/embedded.md: the paper's loop, bit for bit).  -fno-math-errno is NOT set:
# it would change which libm entry points are called, not their results, but the runtime's
# flags stay the host's.
set(_fop_arm_common "-mthumb -ffunction-sections -fdata-sections -ffp-contract=off")
set(CMAKE_C_FLAGS_INIT "${FOP_ARM_CPU_FLAGS} ${_fop_arm_common}")
set(CMAKE_CXX_FLAGS_INIT "${FOP_ARM_CPU_FLAGS} ${_fop_arm_common} -fno-exceptions -fno-rtti -Wno-psabi")
set(CMAKE_ASM_FLAGS_INIT "${FOP_ARM_CPU_FLAGS} -mthumb")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${FOP_ARM_CPU_FLAGS} -mthumb -Wl,--gc-sections")
# Headers only from the host (Eigen is header-only): programs from the cross tools.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
# Release at -O2 (-O3's unrolling grows the generated code by a third for no measured gain
# on these cores: docs/embedded.md).
set(CMAKE_C_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")
