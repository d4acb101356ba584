file(GLOB ML_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
ml_add_test_binary(test_sim SOURCES ${ML_SIM_TESTS} LIBS mlsim)
# white-box: test_physics.c calls the library's mli_deriv (src/sim/internal.h)
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/src/sim ${PROJECT_SOURCE_DIR}/src/sim/core ${PROJECT_SOURCE_DIR}/src/sim/io ${PROJECT_SOURCE_DIR}/src/sim/analyses)
