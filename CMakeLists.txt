cmake_minimum_required(VERSION 3.18)
# The version has one source, pyproject.toml; foptsmc.h's FOPTSMC_VERSION_* must agree.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml _fop_version_line
     REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"$" LIMIT_COUNT 1)
string(REGEX REPLACE "^version = \"(.*)\"$" "\\1" _fop_version "${_fop_version_line}")
if(NOT _fop_version)
  message(FATAL_ERROR "pyproject.toml has no 'version = \"X.Y.Z\"' line")
endif()
project(foptsmc VERSION ${_fop_version} LANGUAGES C CXX)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include/foptsmc.h _fop_header_version
     REGEX "^#define FOPTSMC_VERSION_STRING ")
if(NOT _fop_header_version STREQUAL "#define FOPTSMC_VERSION_STRING \"${PROJECT_VERSION}\"")
  message(FATAL_ERROR "csrc/include/foptsmc.h says '${_fop_header_version}' but "
                      "pyproject.toml's version is ${PROJECT_VERSION}: update the "
                      "FOPTSMC_VERSION_* lines of the header")
endif()
foreach(_part MAJOR MINOR PATCH)
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include/foptsmc.h _fop_line
       REGEX "^#define FOPTSMC_VERSION_${_part} ")
  if(NOT _fop_line STREQUAL "#define FOPTSMC_VERSION_${_part} ${PROJECT_VERSION_${_part}}")
    message(FATAL_ERROR "csrc/include/foptsmc.h: '${_fop_line}' disagrees with "
                        "pyproject.toml's version ${PROJECT_VERSION}")
  endif()
endforeach()

# Layout: generated/ (CasADi output, committed) + csrc/ (hand-written C++ with a C API).
# Targets:  foptsmc (shared, what Python's cffi loads)  foptsmc_static (for embedding),
#           also as foptsmc::foptsmc and foptsmc::foptsmc_static (add_subdirectory, the build
#           tree's export and the installed CMake package all use these names);
#           C unit tests, the example programs and the consumer tests under ctest
#           (FOPTSMC_BUILD_TESTS).
# Embedding: find_package(foptsmc CONFIG), pkg-config foptsmc, or add_subdirectory (also
# from a parent that enabled C only: CXX is enabled here).

# PROJECT_IS_TOP_LEVEL needs CMake 3.21.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(FOPTSMC_IS_TOP_LEVEL ON)
else()
  set(FOPTSMC_IS_TOP_LEVEL OFF)
endif()

# A default build type only for our own build, never written into a parent's cache.
if(FOPTSMC_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(FOPTSMC_IS_TOP_LEVEL AND NOT DEFINED SKBUILD)
  set(_tests_default ON)
else()
  set(_tests_default OFF)
endif()
option(FOPTSMC_BUILD_TESTS "Build the C tests, the example programs and the consumer tests"
       ${_tests_default})
option(FOPTSMC_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FOPTSMC_INSTALL "Install rules, CMake package and pkg-config file"
       ${FOPTSMC_IS_TOP_LEVEL})
# -march=native: the library for this machine's CPU only (AVX2/FMA where it has them).
# OFF by default so that wheels and installed libraries stay portable; `foptsmc bench
# --native-lib` compares such a build with the portable one.
option(FOPTSMC_NATIVE "Compile the library with -march=native (not portable)" OFF)
# A parent project (add_subdirectory) without a build type compiles without optimisation,
# which makes the runtime's steps 5-8x slower: the runtime's own objects then get -O3 and
# NDEBUG (say OFF to follow the parent's flags).  An explicit build type is followed as it
# is (Debug stays -O0: the configure step says so).
option(FOPTSMC_OPTIMIZE_UNTYPED "-O3 -DNDEBUG for the runtime when no build type is set" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Eigen is header-only and used by the C++ sources only: consumers never need it.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)

# A bare-metal target (cmake/toolchains/cortex-m7.cmake, cortex-m4f.cmake): the runtime core
# alone, with its options and the QEMU images (docs/embedded.md); nothing below applies.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  include(cmake/foptsmcEmbedded.cmake)
  return()
endif()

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
  csrc/controller_traj.cpp
  csrc/plant.cpp
  csrc/loop.cpp
  csrc/loop_core.cpp
  csrc/model.cpp
  csrc/bench.cpp
  csrc/realtime.cpp
  csrc/law.cpp)
# generated/: the PUMA 560's robot functions and descriptor, and each built-in law's
# functions and descriptor (symbolic/codegen.py; a new law adds files here, no CMake edit);
# the built-in URDF arms (symbolic/arms.py: UR5, Panda) with every built-in law for each.
file(GLOB FOPTSMC_GENERATED_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/generated/fopgen*.c)
# The arms add about 450 kB of code to the library and 8 s of compiler time at -O3
# (docs/packaging.md); OFF leaves them out (fop_robot_ur5() / fop_robot_panda() then return
# NULL, and Python builds them on first use as any URDF arm).
option(FOPTSMC_BUILTIN_ARMS "Compile the shipped UR5 and Panda (and their laws) into the library" ON)
if(NOT FOPTSMC_BUILTIN_ARMS)
  set(_fop_arm_names "")
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/generated/fopgen_arms.c _fop_arm_lines
       REGEX "^    fop_robot_desc_[a-z0-9_]+,$")
  foreach(_line ${_fop_arm_lines})
    string(REGEX REPLACE "^    fop_robot_desc_([a-z0-9_]+),$" "\\1" _arm "${_line}")
    list(FILTER FOPTSMC_GENERATED_SOURCES EXCLUDE REGEX "/generated/fopgen_(robot_)?${_arm}(_law_[a-z0-9_]+)?\\.c$")
    list(APPEND _fop_arm_names ${_arm})
  endforeach()
  list(FILTER FOPTSMC_GENERATED_SOURCES EXCLUDE REGEX "/generated/fopgen_arms\\.c$")
  list(APPEND FOPTSMC_SOURCES csrc/builtin_arms_off.c)
  message(STATUS "foptsmc: FOPTSMC_BUILTIN_ARMS=OFF: the library leaves out ${_fop_arm_names}")
endif()
list(APPEND FOPTSMC_SOURCES ${FOPTSMC_GENERATED_SOURCES})

add_library(foptsmc_objects OBJECT ${FOPTSMC_SOURCES})
target_include_directories(foptsmc_objects PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include
  ${CMAKE_CURRENT_SOURCE_DIR}/generated)
target_link_libraries(foptsmc_objects PRIVATE Eigen3::Eigen)
target_compile_definitions(foptsmc_objects PRIVATE FOPTSMC_VERSION="${PROJECT_VERSION}")
# Inline C++ (Eigen's templates) stays out of the dynamic symbol table.  No visibility
# preset: a hidden fop_* function could not be exported by the version script below, and
# the header (whose cffi block is plain C) carries no export macro.
# Hidden visibility: only what foptsmc.h marks FOP_API (the fop_* API) is exported, from
# libfoptsmc.so and from any shared object that links libfoptsmc.a (a plugin); the
# generated fopgen_* functions, C++ internals and Eigen's instantiations stay inside.
set_target_properties(foptsmc_objects PROPERTIES VISIBILITY_INLINES_HIDDEN ON
                      C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden)
set(_fop_opt_flags "")
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  if(FOPTSMC_OPTIMIZE_UNTYPED)
    target_compile_options(foptsmc_objects PRIVATE -O3)
    target_compile_definitions(foptsmc_objects PRIVATE NDEBUG)
    set(_fop_opt_flags " -O3 -DNDEBUG")
    message(STATUS "foptsmc: no CMAKE_BUILD_TYPE: the runtime is compiled with -O3 -DNDEBUG "
                   "(FOPTSMC_OPTIMIZE_UNTYPED=OFF: follow the parent's flags)")
  else()
    message(STATUS "foptsmc: no CMAKE_BUILD_TYPE and FOPTSMC_OPTIMIZE_UNTYPED=OFF: the "
                   "runtime is compiled without optimisation (steps 5-8x slower)")
  endif()
elseif(CMAKE_BUILD_TYPE STREQUAL "Debug")
  message(STATUS "foptsmc: Debug build: the runtime is compiled without optimisation "
                 "(steps 5-8x slower than Release)")
endif()
if(FOPTSMC_NATIVE)
  # Eigen's AVX-512 headers trip -Wmaybe-uninitialized in gcc 12: theirs, not ours.
  target_compile_options(foptsmc_objects PRIVATE -march=native
                         $<$<COMPILE_LANGUAGE:CXX>:-Wno-maybe-uninitialized>)
  set(_native_flag " -march=native")
else()
  set(_native_flag "")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}${_fop_opt_flags}${_native_flag}"
       FOPTSMC_FLAGS)
configure_file(csrc/build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated_build/foptsmc_build_info.h)
target_include_directories(foptsmc_objects PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated_build)
target_compile_options(foptsmc_objects PRIVATE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
# CasADi's output has unused parameters by design (-w).  The objects are
# position-independent (they go into the shared library too), and with -fPIC alone the
# compiler must assume that any global function may be interposed at load time: it then
# calls CasADi's helpers (casadi_sq, casadi_sign, casadi_fmax, ...: global functions of the
# generated file) through the PLT, about 200 calls, instead of inlining them.  Nothing is
# interposed (the version script exports only fop_*): -fno-semantic-interposition says so
# (measured: the PUMA's generated law 201 -> 183 ns, its switching signal 18 -> 6 ns).
# -fno-math-errno: nothing reads errno after a generated call, so sqrt is one instruction
# instead of a libm call (around which every live value would be spilled).
include(CheckCCompilerFlag)
check_c_compiler_flag(-fno-semantic-interposition FOPTSMC_HAVE_NO_SEMANTIC_INTERPOSITION)
if(FOPTSMC_HAVE_NO_SEMANTIC_INTERPOSITION)
  set_source_files_properties(${FOPTSMC_GENERATED_SOURCES} PROPERTIES COMPILE_OPTIONS
                              "-w;-fno-semantic-interposition;-fno-math-errno")
else()
  set_source_files_properties(${FOPTSMC_GENERATED_SOURCES} PROPERTIES COMPILE_OPTIONS "-w")
endif()

# The built-in arms' generated functions are compiled twice, for AVX and for the baseline,
# and the loader picks the one this CPU runs (GCC/Clang target_clones on x86-64 ELF), as a
# URDF robot package's are (symbolic/templates/CMakeLists.txt.in, which explains why the
# results are the same bits: AVX without FMA contracts and reorders nothing).  Without it
# the built-in Panda's plant step is about 1.1x slower than the cached build of the same
# URDF (docs/dynamics-vs-pinocchio.md).  The dispatch symbols stay inside: the version
# script below (shared library) and --exclude-libs (plugins linking the static one).  The
# PUMA 560's files are not cloned (its reproduction is built as it always was); nor under
# the sanitizers (an ifunc resolver runs before their run time is set up).
option(FOPTSMC_ARM_CLONES "Compile the built-in arms' generated functions for AVX and the baseline" ON)
if(FOPTSMC_BUILTIN_ARMS AND FOPTSMC_ARM_CLONES AND NOT FOPTSMC_SANITIZE AND NOT APPLE AND NOT WIN32)
  set(_fop_clones "__attribute__((target_clones(\"avx\", \"default\"), flatten))")
  include(CheckCSourceCompiles)
  check_c_source_compiles("
#if !defined(__x86_64__) || !defined(__ELF__)
#error not x86-64 ELF
#endif
${_fop_clones} int fop_twice(int x) { return 2 * x; }
int main(void) { return fop_twice(1) == 2 ? 0 : 1; }" FOPTSMC_HAVE_TARGET_CLONES)
  if(FOPTSMC_HAVE_TARGET_CLONES)
    set(_fop_clones_h ${CMAKE_CURRENT_BINARY_DIR}/fopgen_arms_clones.h)
    file(WRITE ${_fop_clones_h}
         "/* Written by CMakeLists.txt: CasADi's export macro clones each function. */\n#define CASADI_SYMBOL_EXPORT ${_fop_clones}\n")
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/generated/fopgen_arms.c _fop_arm_lines
         REGEX "^    fop_robot_desc_[a-z0-9_]+,$")
    set(_fop_arm_sources "")
    foreach(_line ${_fop_arm_lines})
      string(REGEX REPLACE "^    fop_robot_desc_([a-z0-9_]+),$" "\\1" _arm "${_line}")
      set(_these ${FOPTSMC_GENERATED_SOURCES})
      list(FILTER _these INCLUDE REGEX "/generated/fopgen_${_arm}(_law_[a-z0-9_]+)?\\.c$")
      list(APPEND _fop_arm_sources ${_these})
    endforeach()
    set_property(SOURCE ${_fop_arm_sources} APPEND PROPERTY COMPILE_OPTIONS
                 "-include" "${_fop_clones_h}")
    list(LENGTH _fop_arm_sources _fop_n_cloned)
    message(STATUS "foptsmc: built-in arms cloned for AVX and the baseline (${_fop_n_cloned} files)")
  endif()
endif()

add_library(foptsmc SHARED $<TARGET_OBJECTS:foptsmc_objects>)
add_library(foptsmc_static STATIC $<TARGET_OBJECTS:foptsmc_objects>)
add_library(foptsmc::foptsmc ALIAS foptsmc)
add_library(foptsmc::foptsmc_static ALIAS foptsmc_static)
if(DEFINED SKBUILD)
  set(_fop_install_include foptsmc/include)  # inside the Python package
else()
  set(_fop_install_include ${CMAKE_INSTALL_INCLUDEDIR})
endif()
foreach(t foptsmc foptsmc_static)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/csrc/include>
    $<INSTALL_INTERFACE:${_fop_install_include}>)
endforeach()
set_target_properties(foptsmc_static PROPERTIES OUTPUT_NAME foptsmc)

# The static library holds C++ objects: a C program linking it with the C compiler needs
# the C++ runtime, named here so that no consumer has to (add_subdirectory and the
# exported package alike; pkg-config says the same in Libs.private).
if(APPLE)
  set(_cxx_runtime c++)
else()
  set(_cxx_runtime stdc++)
endif()
set(FOPTSMC_CXX_RUNTIME ${_cxx_runtime} CACHE STRING
    "C++ runtime library a C program linking libfoptsmc.a needs (stdc++, c++)")
mark_as_advanced(FOPTSMC_CXX_RUNTIME)
target_link_libraries(foptsmc_static INTERFACE ${FOPTSMC_CXX_RUNTIME})
# A shared object (a plugin) that links libfoptsmc.a exports nothing of it: hidden
# visibility leaves only the fop_* API and libstdc++'s own template instantiations (its
# namespace std is declared default-visible), and --exclude-libs keeps those inside too,
# so that two plugins embedding different foptsmc builds never interpose on each other.
# (Measured in docs/packaging.md; a plugin that must re-export the C API says OFF.)
option(FOPTSMC_STATIC_EXCLUDE_LIBS
       "Shared objects linking foptsmc_static export none of its symbols" ON)
if(FOPTSMC_STATIC_EXCLUDE_LIBS AND NOT APPLE AND NOT WIN32)
  target_link_options(foptsmc_static INTERFACE "LINKER:--exclude-libs,libfoptsmc.a")
  set(FOPTSMC_PC_EXCLUDE_LIBS " -Wl,--exclude-libs,libfoptsmc.a")
endif()
target_link_libraries(foptsmc_static PUBLIC m)
target_link_libraries(foptsmc PUBLIC m)

# Only the public fop_* API leaves the shared library (generated fopgen_*, the C++
# internals and Eigen's instantiations stay inside): hidden visibility above, and this
# version script besides (it also hides what a static C++ runtime might bring).
if(NOT APPLE AND NOT WIN32)
  set(_map ${CMAKE_CURRENT_SOURCE_DIR}/cmake/foptsmc.map)
  target_link_options(foptsmc PRIVATE "LINKER:--version-script=${_map}")
  set_target_properties(foptsmc PROPERTIES LINK_DEPENDS ${_map})
endif()

if(DEFINED SKBUILD)
  # Inside the Python package: foptsmc/libfoptsmc.so and foptsmc/include/foptsmc.h,
  # found at run time with importlib.resources.  (No SONAME symlinks: wheels copy them.)
  # SONAME libfoptsmc.so without the version suffix (a C program linked against the
  # wheel's library records that name and finds it through its rpath).
  target_link_options(foptsmc PRIVATE "LINKER:-soname,libfoptsmc.so")
  install(TARGETS foptsmc EXPORT foptsmcTargets LIBRARY DESTINATION foptsmc)
  install(FILES csrc/include/foptsmc.h DESTINATION foptsmc/include)
  # For C users who install with pip: a CMake package (foptsmc::foptsmc) and a .pc file in
  # the package (CMAKE_PREFIX_PATH / PKG_CONFIG_PATH from `foptsmc c-config`).
  include(cmake/foptsmcWheel.cmake)
  # The out-of-line cffi ABI module (declarations parsed at build time, not at import).
  find_package(Python COMPONENTS Interpreter REQUIRED)
  set(_cffi_out ${CMAKE_CURRENT_BINARY_DIR}/_fop_cffi.py)
  add_custom_command(OUTPUT ${_cffi_out}
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/gen_cffi.py
            ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include/foptsmc.h ${_cffi_out}
    DEPENDS csrc/include/foptsmc.h cmake/gen_cffi.py bindings/foptsmc/_cdef.py
    COMMENT "cffi: out-of-line ABI module from foptsmc.h" VERBATIM)
  add_custom_target(foptsmc_cffi ALL DEPENDS ${_cffi_out})
  install(FILES ${_cffi_out} DESTINATION foptsmc)
  # A Python module installed by CMake: importing it is what makes an editable install
  # (editable.rebuild in pyproject.toml) rebuild the library when csrc/ or generated/ changed.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/_build.py
       "\"\"\"Written by CMake: the build the C library came from.\"\"\"\nBUILD_INFO = \"${FOPTSMC_FLAGS}\"\n")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_build.py DESTINATION foptsmc)
else()
  # ABI policy (docs/packaging.md): 0.x -- a minor release may break the ABI, so the
  # SONAME carries major.minor (libfoptsmc.so.0.1); from 1.0 on, the major version only.
  if(PROJECT_VERSION_MAJOR EQUAL 0)
    set(_fop_soversion 0.${PROJECT_VERSION_MINOR})
  else()
    set(_fop_soversion ${PROJECT_VERSION_MAJOR})
  endif()
  set_target_properties(foptsmc PROPERTIES VERSION ${PROJECT_VERSION}
                        SOVERSION ${_fop_soversion})
  if(FOPTSMC_INSTALL)
    include(cmake/foptsmcPackage.cmake)
  endif()
endif()

if(FOPTSMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(csrc/tests)
  add_subdirectory(examples)
  if(NOT FOPTSMC_SANITIZE)
    add_subdirectory(tests/consumers)
  endif()
endif()

# The host side of the embedded comparison (docs/embedded.md): embedded/paper_loop.c, the
# paper's loop as the emulated Cortex-M images run it, here checked against fop_loop_run
# (same hash, or the test fails); scripts/embedded_ci.sh compares its log with the targets'
# (and the aarch64 build's, where ctest runs it under qemu-aarch64).
if(FOPTSMC_BUILD_TESTS)
  add_executable(embedded_paper_loop embedded/paper_loop.c embedded/board_common.c
                 embedded/board_host.c)
  target_compile_definitions(embedded_paper_loop PRIVATE FOP_HOST_CHECK=1)
  target_include_directories(embedded_paper_loop PRIVATE embedded)
  target_link_libraries(embedded_paper_loop PRIVATE foptsmc_static m)
  add_test(NAME embedded_paper_loop_host COMMAND embedded_paper_loop)
  set_tests_properties(embedded_paper_loop_host PROPERTIES PASS_REGULAR_EXPRESSION "result ok")
  # A static cross build (cmake/toolchains/aarch64-linux.cmake): the allocation counter's
  # malloc and libc.a's are both linked; the first, the test's, must win.
  if(CMAKE_CROSSCOMPILING AND TARGET test_no_alloc AND CMAKE_EXE_LINKER_FLAGS MATCHES "-static")
    target_link_options(test_no_alloc PRIVATE -Wl,--allow-multiple-definition)
  endif()
endif()
