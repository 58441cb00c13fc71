# Consumer tests (run.cmake): C-only projects embedding foptsmc through add_subdirectory,
# find_package (installed prefix and build tree) and pkg-config.  Not under FOPTSMC_SANITIZE.
set(_run ${CMAKE_COMMAND}
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -DGENERATOR=${CMAKE_GENERATOR}
  -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
  -DC_COMPILER=${CMAKE_C_COMPILER} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DEIGEN_DIR=${Eigen3_DIR} -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DCONFIG=$<CONFIG>)
set(_script ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)

add_test(NAME consumer_subdirectory COMMAND ${_run} -DSTEP=subdirectory -P ${_script})
set_tests_properties(consumer_subdirectory PROPERTIES TIMEOUT 300 LABELS consumer)

if(FOPTSMC_INSTALL AND NOT DEFINED SKBUILD)
  add_test(NAME consumer_install COMMAND ${_run} -DSTEP=install -P ${_script})
  set_tests_properties(consumer_install PROPERTIES FIXTURES_SETUP foptsmc_prefix)
  foreach(step find_package pkgconfig)
    add_test(NAME consumer_${step} COMMAND ${_run} -DSTEP=${step} -P ${_script})
    set_tests_properties(consumer_${step} PROPERTIES
      FIXTURES_REQUIRED foptsmc_prefix TIMEOUT 300 LABELS consumer)
  endforeach()
  set_tests_properties(consumer_pkgconfig PROPERTIES
    SKIP_REGULAR_EXPRESSION "SKIPPED: pkg-config not found")
  set_tests_properties(consumer_install PROPERTIES LABELS consumer)
endif()
