add_executable(microlift main.c util.c cmd_sim.c)
target_link_libraries(microlift PRIVATE mlsim)
