# optimal manoeuvres: the control law, its file, the solver; the full paper cases are slow
# (nosanitize), small variants run everywhere
ml_add_test_binary(test_optimize SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_optimize.c LIBS mlsim)
# white-box: the solver on test functions (mli_opt_maximize, src/sim/internal.h)
target_include_directories(test_optimize PRIVATE ${PROJECT_SOURCE_DIR}/src/sim ${PROJECT_SOURCE_DIR}/src/sim/core ${PROJECT_SOURCE_DIR}/src/sim/io ${PROJECT_SOURCE_DIR}/src/sim/analyses)
ml_add_test_binary(test_optimize_slow SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_optimize_slow.c
                   LIBS mlsim LABELS nosanitize)
foreach(case round_trip infeasible_goal fd_asked usage)
  add_test(NAME optimize_cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_optimize.sh
           $<TARGET_FILE:microlift> ${case})
  # optimize draws its plots (PLplot, cairo, fontconfig keep their caches to exit by design:
  # LeakSanitizer is told of them as in ml_add_cli_tests)
  set_tests_properties(optimize_cli.${case} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    TIMEOUT 600 ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/src/plot/lsan.supp:print_suppressions=0")
endforeach()
# white-box: the exact gradients (tangent.c, src/sim/internal.h) against central differences
ml_add_test_binary(test_tangent SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_tangent.c LIBS mlsim)
target_include_directories(test_tangent PRIVATE ${PROJECT_SOURCE_DIR}/src/sim ${PROJECT_SOURCE_DIR}/src/sim/core ${PROJECT_SOURCE_DIR}/src/sim/io ${PROJECT_SOURCE_DIR}/src/sim/analyses)
