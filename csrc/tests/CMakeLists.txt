foreach(name test_model test_fractional test_controller test_robot test_trajectory
             test_generic_loop)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE foptsmc_static)
  add_test(NAME ${name} COMMAND ${name})
endforeach()

# The allocation counter interposes malloc; sanitizers interpose it too, so it is built
# only in the plain configuration.
if(NOT FOPTSMC_SANITIZE)
  add_executable(test_no_alloc test_no_alloc.c)
  target_link_libraries(test_no_alloc PRIVATE foptsmc_static)
  add_test(NAME test_no_alloc COMMAND test_no_alloc)
endif()
