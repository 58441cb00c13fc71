foreach(name test_model test_fractional test_controller test_controller_traj test_robot
             test_trajectory test_law
             test_generic_loop test_loop_options test_builtin_arms)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE foptsmc_static)
  add_test(NAME ${name} COMMAND ${name})
endforeach()
# A controller step, a plant step and a loop chunk on a 64 KiB pthread stack, painted to
# measure what they touch (docs/embedding.md, "Stack").
find_package(Threads REQUIRED)
add_executable(test_stack test_stack.c)
target_link_libraries(test_stack PRIVATE foptsmc_static Threads::Threads)
add_test(NAME test_stack COMMAND test_stack)
# Under ASan + UBSan frames are larger and partly elsewhere: a 1 MiB stack, no budget.
if(FOPTSMC_SANITIZE)
  target_compile_definitions(test_stack PRIVATE FOPTSMC_TEST_SANITIZED=1)
endif()
# With or without the built-in UR5 and Panda (FOPTSMC_BUILTIN_ARMS).
if(FOPTSMC_BUILTIN_ARMS)
  target_compile_definitions(test_builtin_arms PRIVATE FOPTSMC_TEST_ARMS=1)
  target_compile_definitions(test_stack PRIVATE FOPTSMC_TEST_ARMS=1)
else()
  target_compile_definitions(test_builtin_arms PRIVATE FOPTSMC_TEST_ARMS=0)
  target_compile_definitions(test_stack PRIVATE FOPTSMC_TEST_ARMS=0)
endif()

# Seeded random fuzz driver of the whole C API (default seed, 10^4 cases; also under the
# sanitizers).  `fuzz_c_api SEED CASES` for other runs.
add_executable(fuzz_c_api fuzz_c_api.c)
target_link_libraries(fuzz_c_api PRIVATE foptsmc_static)
add_test(NAME fuzz_c_api COMMAND fuzz_c_api)
# The limit is a watchdog against a hang, not a timing: under ASan + UBSan on a busy 2-core
# machine the 10^4 cases took 292 s (2026-12-18), so it is generous.
set_tests_properties(fuzz_c_api PROPERTIES TIMEOUT 900)

# The allocation counter interposes malloc; sanitizers interpose it too, so it is built
# only in the plain configuration.
if(NOT FOPTSMC_SANITIZE)
  add_executable(test_no_alloc test_no_alloc.c)
  target_link_libraries(test_no_alloc PRIVATE foptsmc_static)
  add_test(NAME test_no_alloc COMMAND test_no_alloc)
endif()

# libfoptsmc.so exports the fop_* API and nothing else (hidden visibility + FOP_API, and
# cmake/foptsmc.map); a shared plugin that embeds libfoptsmc.a exports its own entry point
# and nothing of foptsmc (hidden visibility + --exclude-libs from foptsmc_static).
if(NOT APPLE AND NOT WIN32)
  find_program(FOPTSMC_NM NAMES ${CMAKE_NM} nm)
  if(FOPTSMC_NM)
    add_test(NAME shared_exports_only_api
             COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:foptsmc> -DNM=${FOPTSMC_NM}
                     -P ${PROJECT_SOURCE_DIR}/cmake/check_exports.cmake)
    if(NOT FOPTSMC_SANITIZE)
      add_library(test_plugin SHARED test_plugin.c)
      target_link_libraries(test_plugin PRIVATE foptsmc_static)
      add_test(NAME plugin_exports_only_api
               COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:test_plugin> -DNM=${FOPTSMC_NM}
                       -DALLOW=^test_plugin_step$ -DAPI=NONE
                       -P ${PROJECT_SOURCE_DIR}/cmake/check_exports.cmake)
    endif()
  endif()
endif()
