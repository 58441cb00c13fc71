# The runtime core for a bare-metal target (CMAKE_SYSTEM_NAME Generic: the toolchain files
# cmake/toolchains/cortex-m7.cmake, cortex-m4f.cmake), included by CMakeLists.txt in place
# of the host build.  docs/embedded.md has the measurements; README the commands.
#
#   foptsmc_static  (alias foptsmc::foptsmc_static) the core: robot and law descriptors,
#                   controller, fractional engine, trajectories, plant (for tests), status;
#                   none of the host loops (fop_loop_*, fop_rt_run, fop_bench_*: threads,
#                   clocks, file I/O).  C++17 with -fno-exceptions -fno-rtti, no TLS
#                   (FOPTSMC_NO_TLS: fop_last_error() is one buffer), no stdio (messages
#                   are formatted into buffers at create), no heap after create.
#   FOPTSMC_ARMS    which built-in arms are linked (puma560 ur5 panda; the PUMA 560's robot
#                   functions are always in: it is the default robot and carries the
#                   shared generated functions, the paper's trajectory and T1/T2)
#   FOPTSMC_LAWS    which built-in laws, for each of those arms (foptsmc baseline
#                   computed_torque super_twisting foptsmc_tde foptsmc_tde_hybrid).  The
#                   typed API (fop_controller_create_foptsmc, fop_foptsmc_params_default,
#                   ...) needs the PUMA 560's foptsmc and baseline laws; the generic API
#                   (fop_controller_create with fop_law_builtin_for) any.
#   FOPTSMC_EMBEDDED_IMAGES  the QEMU images of embedded/ (mps2 boards): paper_loop.elf,
#                   step_count.elf, and one step_count image per linked arm x law for the
#                   footprint (image_<arm>_<law>.elf).
set(CMAKE_POSITION_INDEPENDENT_CODE OFF)
enable_language(ASM)
set(_fop_all_arms puma560 ur5 panda)
set(_fop_all_laws foptsmc baseline computed_torque super_twisting foptsmc_tde foptsmc_tde_hybrid)
set(FOPTSMC_ARMS "${_fop_all_arms}" CACHE STRING "Built-in arms linked (subset of: ${_fop_all_arms})")
set(FOPTSMC_LAWS "${_fop_all_laws}" CACHE STRING "Built-in laws linked (subset of: ${_fop_all_laws})")
# A controller-only image: the arms' model and plant functions (mass, bias, gravity,
# coriolis, plant, inverse_dynamics) are reachable only through the robot descriptors,
# which no linker can drop.  OFF replaces them at link time (-Wl,--wrap) by stubs that
# fail, so the image holds the laws' functions alone: fop_controller_* work as before;
# fop_robot_mass/bias/gravity/coriolis, fop_model_* and fop_plant_* steps return
# FOP_ERR_GENERATED.  (The Panda: -45 kB of .text.)
# Single precision: the laws' generated code (casadi_real = float, float constants and
# math functions: csrc/casadi_float.h), the controller's buffers and the fractional engine
# in float (csrc/real.hpp); the API stays double (converted at the step), and
# fop_controller_step_real (foptsmc_real.h) takes floats.  The arms' model, plant,
# trajectories and the engine's design stay double.
set(FOPTSMC_REAL double CACHE STRING "Real type of the controller's path: double or float")
set_property(CACHE FOPTSMC_REAL PROPERTY STRINGS double float)
if(NOT FOPTSMC_REAL MATCHES "^(double|float)$")
  message(FATAL_ERROR "FOPTSMC_REAL must be double or float, not '${FOPTSMC_REAL}'")
endif()
option(FOPTSMC_MODEL_FUNCTIONS "Link the arms' model and plant functions (OFF: controller-only image)" ON)
# One torque stage per law: the TDE laws (foptsmc_tde, foptsmc_tde_hybrid) have two, the
# full one and torque_plain (run while their FOP_PARAM_PLAIN_ZERO rows -- tau_max, v_max --
# are all 0: the same result without those options' arithmetic).  OFF forwards torque_plain
# to the full stage at link time (-Wl,--wrap), so torque_plain's code is not linked: the
# same torques (the tau hashes of step_count.elf and step_count_one_stage.elf are equal,
# checked by scripts/embedded_ci.sh), a slower step for those laws, -22 kB of .text for the
# Panda's hybrid.  The footprint images are built so.
option(FOPTSMC_PLAIN_TORQUE "Link the TDE laws' torque_plain stage (OFF: the full stage only)" ON)
option(FOPTSMC_EMBEDDED_IMAGES "Build the QEMU images of embedded/ (tests, counts, footprint)" ON)
foreach(_a ${FOPTSMC_ARMS})
  if(NOT _a IN_LIST _fop_all_arms)
    message(FATAL_ERROR "FOPTSMC_ARMS: unknown arm '${_a}' (built in: ${_fop_all_arms})")
  endif()
endforeach()
foreach(_l ${FOPTSMC_LAWS})
  if(NOT _l IN_LIST _fop_all_laws)
    message(FATAL_ERROR "FOPTSMC_LAWS: unknown law '${_l}' (built in: ${_fop_all_laws})")
  endif()
endforeach()

set(_fop_core_sources
  csrc/status.cpp csrc/workspace.cpp csrc/robot.cpp csrc/trajectory.cpp csrc/fractional.cpp
  csrc/params.cpp csrc/controller.cpp csrc/controller_traj.cpp csrc/plant.cpp csrc/model.cpp
  csrc/law.cpp csrc/controller_real.cpp csrc/monitor.cpp)
set(_fop_gen ${CMAKE_CURRENT_SOURCE_DIR}/generated)
set(_fop_gen_sources ${_fop_gen}/fopgen.c ${_fop_gen}/fopgen_robot_puma560.c)
set(_fop_law_functions "")
set(_fop_law_descriptors "")
foreach(_a ${FOPTSMC_ARMS})
  if(NOT _a STREQUAL "puma560")
    list(APPEND _fop_gen_sources ${_fop_gen}/fopgen_${_a}.c ${_fop_gen}/fopgen_robot_${_a}.c)
  endif()
  foreach(_l ${FOPTSMC_LAWS})
    if(_a STREQUAL "puma560")
      list(APPEND _fop_law_functions ${_fop_gen}/fopgen_law_${_l}.c)
      list(APPEND _fop_law_descriptors ${_fop_gen}/fopgen_law_${_l}_puma560.c)
    else()
      list(APPEND _fop_law_functions ${_fop_gen}/fopgen_${_a}_law_${_l}.c)
      list(APPEND _fop_law_descriptors ${_fop_gen}/fopgen_${_a}_law_${_l}_${_a}.c)
    endif()
  endforeach()
endforeach()
list(APPEND _fop_gen_sources ${_fop_law_functions} ${_fop_law_descriptors})

# The tables of generated/fopgen_laws.c and fopgen_arms.c for a selection (generated/ is
# not touched): fop_law_builtin* and fop_robot_builtin see only what is linked; an arm left
# out gets a descriptor function returning NULL, as with FOPTSMC_BUILTIN_ARMS=OFF.
function(fop_write_tables file arms laws)
  set(decl "")
  set(puma "")
  set(arm_descs "")
  set(arm_laws "")
  set(stubs "")
  set(n_puma 0)
  set(n_arms 0)
  set(n_arm_laws 0)
  foreach(a ur5 panda)
    if(a IN_LIST arms)
      string(APPEND decl "const fop_robot_desc *fop_robot_desc_${a}(void);\n")
      string(APPEND arm_descs "    fop_robot_desc_${a},\n")
      math(EXPR n_arms "${n_arms} + 1")
    else()
      string(APPEND stubs "const fop_robot_desc *fop_robot_desc_${a}(void) { return 0; }\n")
    endif()
  endforeach()
  foreach(a ${_fop_all_arms})
    if(NOT a IN_LIST arms)
      continue()
    endif()
    foreach(l ${_fop_all_laws})
      if(NOT l IN_LIST laws)
        continue()
      endif()
      string(APPEND decl "const fop_law_desc *fop_law_desc_${a}_${l}(void);\n")
      if(a STREQUAL "puma560")
        string(APPEND puma "    fop_law_desc_${a}_${l},\n")
        math(EXPR n_puma "${n_puma} + 1")
      else()
        string(APPEND arm_laws "    fop_law_desc_${a}_${l},\n")
        math(EXPR n_arm_laws "${n_arm_laws} + 1")
      endif()
    endforeach()
  endforeach()
  foreach(v puma arm_descs arm_laws)
    if("${${v}}" STREQUAL "")
      set(${v} "    0, /* none: C has no empty arrays; the count is 0 */\n")
    endif()
  endforeach()
  file(WRITE ${file}.tmp
"/* Written by cmake/foptsmcEmbedded.cmake: the built-in tables of generated/fopgen_laws.c
 * and generated/fopgen_arms.c for arms {${arms}} x laws {${laws}}. */
#include \"foptsmc.h\"

${decl}${stubs}
const fop_law_desc *(*const fopgen_builtin_laws[])(void) = {
${puma}};
const int fopgen_n_builtin_laws = ${n_puma};
const fop_robot_desc *(*const fopgen_builtin_arms[])(void) = {
${arm_descs}};
const int fopgen_n_builtin_arms = ${n_arms};
const fop_law_desc *(*const fopgen_arm_laws[])(void) = {
${arm_laws}};
const int fopgen_n_arm_laws = ${n_arm_laws};
")
  configure_file(${file}.tmp ${file} COPYONLY)
endfunction()

set(_fop_tables ${CMAKE_CURRENT_BINARY_DIR}/fop_tables.c)
fop_write_tables(${_fop_tables} "${FOPTSMC_ARMS}" "${FOPTSMC_LAWS}")

add_library(foptsmc_objects OBJECT ${_fop_core_sources} ${_fop_gen_sources})
target_include_directories(foptsmc_objects PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include ${CMAKE_CURRENT_SOURCE_DIR}/generated)
target_link_libraries(foptsmc_objects PRIVATE Eigen3::Eigen)
target_compile_definitions(foptsmc_objects PRIVATE FOPTSMC_VERSION="${PROJECT_VERSION}"
                           FOPTSMC_NO_TLS=1 FOPTSMC_NO_CLONES=1)
# Eigen's own asserts and its static allocation checks: off (NDEBUG in Release); no
# vectorisation on these cores.
target_compile_options(foptsmc_objects PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>)
set_source_files_properties(${_fop_gen_sources} PROPERTIES COMPILE_OPTIONS "-w;-fno-math-errno")
if(FOPTSMC_REAL STREQUAL "float")
  target_compile_definitions(foptsmc_objects PUBLIC FOPTSMC_REAL_FLOAT=1)
  set_property(SOURCE ${_fop_law_functions} ${_fop_law_descriptors} APPEND PROPERTY
               COMPILE_OPTIONS "-Dcasadi_real=float")
  set_property(SOURCE ${_fop_law_functions} APPEND PROPERTY COMPILE_OPTIONS
               "-fsingle-precision-constant" "-include" "${CMAKE_CURRENT_SOURCE_DIR}/csrc/casadi_float.h")
endif()


# The core without tables (for the footprint images, each with its own tables), and the
# library a user links: the core with the configured selection's tables.
add_library(foptsmc_core STATIC $<TARGET_OBJECTS:foptsmc_objects>)
add_library(foptsmc_static STATIC $<TARGET_OBJECTS:foptsmc_objects> ${_fop_tables})
target_include_directories(foptsmc_static PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include)
target_include_directories(foptsmc_static PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/generated)
target_link_libraries(foptsmc_static PUBLIC m)
if(FOPTSMC_REAL STREQUAL "float")
  target_compile_definitions(foptsmc_static INTERFACE FOPTSMC_REAL_FLOAT=1)
  target_compile_definitions(foptsmc_core INTERFACE FOPTSMC_REAL_FLOAT=1)
endif()
add_library(foptsmc::foptsmc_static ALIAS foptsmc_static)

# The stubs and link options of a controller-only image for `arms` (the PUMA 560 always).
function(fop_model_wrap target scope arms)
  set(fns "")
  foreach(a puma560 ${arms})
    if(a STREQUAL "puma560")
      set(pre fopgen_)
    else()
      set(pre fopgen_${a}_)
    endif()
    foreach(f mass bias gravity coriolis plant inverse_dynamics)
      list(APPEND fns ${pre}${f})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES fns)
  set(src "/* Written by cmake/foptsmcEmbedded.cmake (FOPTSMC_MODEL_FUNCTIONS=OFF): the arms'\n * model and plant functions replaced by failing stubs (-Wl,--wrap). */\n")
  set(opts "")
  foreach(f ${fns})
    string(APPEND src "int __wrap_${f}(const double **a, double **r, long long *iw, double *w, int m) {\n    (void)a; (void)r; (void)iw; (void)w; (void)m;\n    return 1;\n}\n")
    list(APPEND opts "-Wl,--wrap=${f}")
  endforeach()
  set(file ${CMAKE_CURRENT_BINARY_DIR}/model_stubs_${target}.c)
  file(WRITE ${file}.tmp "${src}")
  configure_file(${file}.tmp ${file} COPYONLY)
  target_sources(${target} PRIVATE ${file})
  target_link_options(${target} ${scope} ${opts})
endfunction()
if(NOT FOPTSMC_MODEL_FUNCTIONS)
  fop_model_wrap(foptsmc_static INTERFACE "${FOPTSMC_ARMS}")
endif()

# FOPTSMC_PLAIN_TORQUE=OFF for `target`: each linked TDE law's torque_plain (and its work
# and signature functions) forwarded to the law's full torque stage (the same arguments).
function(fop_plain_wrap target scope arms laws)
  set(src "/* Written by cmake/foptsmcEmbedded.cmake (FOPTSMC_PLAIN_TORQUE=OFF): the TDE laws'\n * torque_plain forwarded to their full torque stage (-Wl,--wrap). */\n#include \"foptsmc.h\"\n")
  set(opts "")
  foreach(a ${arms})
    foreach(l foptsmc_tde foptsmc_tde_hybrid)
      if(NOT l IN_LIST laws)
        continue()
      endif()
      if(a STREQUAL "puma560")
        set(f fopgen_${l}_torque)
      else()
        set(f fopgen_${a}_${l}_torque)
      endif()
      string(APPEND src
"int ${f}(const double **, double **, long long *, double *, int);
int __wrap_${f}_plain(const double **a, double **r, long long *iw, double *w, int m) {
    return ${f}(a, r, iw, w, m);
}
int ${f}_work(long long *, long long *, long long *, long long *);
int __wrap_${f}_plain_work(long long *a, long long *r, long long *iw, long long *w) {
    return ${f}_work(a, r, iw, w);
}
long long ${f}_n_in(void);
long long __wrap_${f}_plain_n_in(void) { return ${f}_n_in(); }
long long ${f}_n_out(void);
long long __wrap_${f}_plain_n_out(void) { return ${f}_n_out(); }
const long long *${f}_sparsity_in(long long);
const long long *__wrap_${f}_plain_sparsity_in(long long i) { return ${f}_sparsity_in(i); }
const long long *${f}_sparsity_out(long long);
const long long *__wrap_${f}_plain_sparsity_out(long long i) { return ${f}_sparsity_out(i); }
")
      foreach(suffix "" _work _n_in _n_out _sparsity_in _sparsity_out)
        list(APPEND opts "-Wl,--wrap=${f}_plain${suffix}")
      endforeach()
    endforeach()
  endforeach()
  set(file ${CMAKE_CURRENT_BINARY_DIR}/plain_forward_${target}.c)
  file(WRITE ${file}.tmp "${src}")
  configure_file(${file}.tmp ${file} COPYONLY)
  target_sources(${target} PRIVATE ${file})
  target_link_options(${target} ${scope} ${opts})
endfunction()
if(NOT FOPTSMC_PLAIN_TORQUE)
  fop_plain_wrap(foptsmc_static INTERFACE "${FOPTSMC_ARMS}" "${FOPTSMC_LAWS}")
endif()
message(STATUS "foptsmc: embedded core for ${CMAKE_SYSTEM_PROCESSOR} (${FOPTSMC_REAL}): arms "
               "{${FOPTSMC_ARMS}} x laws {${FOPTSMC_LAWS}}")

if(FOPTSMC_EMBEDDED_IMAGES)
  include(${CMAKE_CURRENT_SOURCE_DIR}/embedded/images.cmake)
endif()
