add_executable(bench_step bench_step.c)
target_link_libraries(bench_step PRIVATE mlsim)
