# microlift study: definitions, resuming after kill -9, shards merged, GNU parallel and a
# real single-node Slurm (both skipped, never passed, where the tool is missing)
ml_add_cli_tests(study_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli_study.sh definition list
                 resume_after_kill changed_definition shards_merge parallel modes trim sim_together)
add_test(NAME study_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm.sh
         $<TARGET_FILE:microlift> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# the study's plot (study.png) goes through PLplot and fontconfig, whose caches live to the
# exit by design: LeakSanitizer is told of them as in ml_add_cli_tests
set_tests_properties(study_slurm PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/src/plot/lsan.supp:print_suppressions=0")
set_tests_properties(study_cli.parallel PROPERTIES SKIP_RETURN_CODE 77)
# under ASan on a loaded 2-core machine a case of several small studies took 215 s, near the
# cli tests' 300 s: the study cases get room, each of their waits is bounded on its own
foreach(c definition list resume_after_kill changed_definition shards_merge parallel modes trim sim_together)
  set_tests_properties(study_cli.${c} PROPERTIES TIMEOUT 900)
endforeach()
