# The QEMU images (mps2 boards) of embedded/: start-up code, linker script, the heap that
# traps after init, semihosting output (included by cmake/foptsmcEmbedded.cmake).
set(_emb ${CMAKE_CURRENT_SOURCE_DIR}/embedded)
add_library(fop_board STATIC ${_emb}/startup.c ${_emb}/heap.c ${_emb}/board_common.c
            ${_emb}/cxx_support.cpp)
target_include_directories(fop_board PUBLIC ${_emb})
set(_fop_image_link -T${_emb}/mps2.ld -nostartfiles --specs=nano.specs --specs=nosys.specs
    -Wl,--no-warn-rwx-segments -Wl,-Map=$<TARGET_PROPERTY:NAME>.map
    -Wl,--wrap=malloc,--wrap=free,--wrap=calloc,--wrap=realloc,--wrap=memalign
    -Wl,--wrap=_malloc_r,--wrap=_free_r,--wrap=_calloc_r,--wrap=_realloc_r,--wrap=_memalign_r)

# An image: one program + the board + the core with a table object (default: the
# configured selection's, inside foptsmc_static).
function(fop_image name main)
  add_executable(${name} ${main} ${ARGN})
  set_target_properties(${name} PROPERTIES SUFFIX .elf)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include ${_emb})
  target_link_options(${name} PRIVATE ${_fop_image_link})
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${_emb}/mps2.ld)
endfunction()

fop_image(paper_loop ${_emb}/paper_loop.c)
target_link_libraries(paper_loop PRIVATE foptsmc_static fop_board stdc++ m)
fop_image(step_count ${_emb}/step_count.c)
target_link_libraries(step_count PRIVATE foptsmc_static fop_board stdc++ m)

# The counts with one torque stage per law (FOPTSMC_PLAIN_TORQUE=OFF, as in the footprint
# images): embedded_ci.sh checks that every tau hash equals step_count.elf's.
fop_image(step_count_one_stage ${_emb}/step_count.c)
target_link_libraries(step_count_one_stage PRIVATE foptsmc_core fop_board stdc++ m)
target_sources(step_count_one_stage PRIVATE ${_fop_tables})
fop_plain_wrap(step_count_one_stage PRIVATE "${FOPTSMC_ARMS}" "${FOPTSMC_LAWS}")
if(NOT FOPTSMC_MODEL_FUNCTIONS)
  fop_model_wrap(step_count_one_stage PRIVATE "${FOPTSMC_ARMS}")
endif()

# The counts with a coarser SOE kernel (fop_frac_config.tolerance 1e-7 instead of 1e-10:
# fewer exponential terms; float's own resolution is 6e-8).
fop_image(step_count_tol7 ${_emb}/step_count.c)
target_compile_definitions(step_count_tol7 PRIVATE FOP_COUNT_TOLERANCE=1e-7)
target_link_libraries(step_count_tol7 PRIVATE foptsmc_static fop_board stdc++ m)
set_target_properties(step_count_tol7 PROPERTIES EXCLUDE_FROM_ALL ON)

# The paper's scenario (10 s) for the accuracy table, and the engine alone.
fop_image(paper_loop_10s ${_emb}/paper_loop.c)
target_compile_definitions(paper_loop_10s PRIVATE FOP_LOOP_SECONDS=10.0 FOP_LOOP_EVERY=1000)
target_link_libraries(paper_loop_10s PRIVATE foptsmc_static fop_board stdc++ m)
set_target_properties(paper_loop_10s PROPERTIES EXCLUDE_FROM_ALL ON)
fop_image(frac_error ${_emb}/frac_error.c)
target_link_libraries(frac_error PRIVATE foptsmc_static fop_board stdc++ m)

# One image per linked arm x law: what a user's controller image with one arm and one law
# takes (embedded/user_image.c: no plant, no trajectory; the model functions not linked,
# as with FOPTSMC_MODEL_FUNCTIONS=OFF; one torque stage, as with FOPTSMC_PLAIN_TORQUE=OFF);
# step_count.elf has the counts of every pair.
set(_fop_footprint_images "")
foreach(_a ${FOPTSMC_ARMS})
  foreach(_l ${FOPTSMC_LAWS})
    set(_t ${CMAKE_CURRENT_BINARY_DIR}/tables_${_a}_${_l}.c)
    fop_write_tables(${_t} "${_a}" "${_l}")
    fop_image(image_${_a}_${_l} ${_emb}/user_image.c ${_t})
    target_compile_definitions(image_${_a}_${_l} PRIVATE FOP_ONLY_ARM="${_a}" FOP_ONLY_LAW="${_l}")
    target_link_libraries(image_${_a}_${_l} PRIVATE foptsmc_core fop_board stdc++ m)
    fop_model_wrap(image_${_a}_${_l} PRIVATE "${_a}")
    fop_plain_wrap(image_${_a}_${_l} PRIVATE "${_a}" "${_l}")
    list(APPEND _fop_footprint_images image_${_a}_${_l})
  endforeach()
endforeach()
add_custom_target(footprint_images DEPENDS ${_fop_footprint_images})

# The C library's math functions alone (compared with the host's by embedded_ci.sh).
fop_image(libm_probe ${_emb}/libm_probe.c)
target_link_libraries(libm_probe PRIVATE fop_board m)
