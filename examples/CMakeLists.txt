add_executable(paper_loop paper_loop.c)
target_link_libraries(paper_loop PRIVATE foptsmc_static)
add_test(NAME paper_loop COMMAND paper_loop 10)
