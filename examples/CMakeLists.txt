add_executable(paper_loop paper_loop.c)
target_link_libraries(paper_loop PRIVATE foptsmc::foptsmc_static)
add_test(NAME paper_loop COMMAND paper_loop 10)
set_tests_properties(paper_loop PROPERTIES PASS_REGULAR_EXPRESSION "guarantee: held\n")

add_executable(rt_loop rt_loop.c)
target_link_libraries(rt_loop PRIVATE foptsmc::foptsmc_static)
# Smoke run only: it must run and report; no jitter figure is asserted.
add_test(NAME rt_loop_smoke COMMAND rt_loop 0.2)

add_executable(long_run long_run.c)
target_link_libraries(long_run PRIVATE foptsmc::foptsmc_static)
add_test(NAME long_run COMMAND long_run 20)

# The README's C example (tests/test_readme.py checks that the README shows this file).
add_executable(readme_example readme_example.c)
target_link_libraries(readme_example PRIVATE foptsmc::foptsmc_static)
add_test(NAME readme_example COMMAND readme_example)
set_tests_properties(readme_example PROPERTIES PASS_REGULAR_EXPRESSION "status 0, tau = ")

# The guarantee monitor in a loop of one's own (docs/monitor.md): held without a limit;
# with an actuator that clips at 60 N m (below the PUMA shoulder's gravity load) the error
# still settles, but the command saturated after t0 and the monitor says so.
add_executable(own_loop_monitor own_loop_monitor.c)
target_link_libraries(own_loop_monitor PRIVATE foptsmc::foptsmc_static)
add_test(NAME own_loop_monitor COMMAND own_loop_monitor)
set_tests_properties(own_loop_monitor PROPERTIES PASS_REGULAR_EXPRESSION "guarantee: held\n")
add_test(NAME own_loop_monitor_saturated COMMAND own_loop_monitor 60)
set_tests_properties(own_loop_monitor_saturated PROPERTIES
                     PASS_REGULAR_EXPRESSION "guarantee: not held: saturated \\(")
