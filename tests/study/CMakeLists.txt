# microlift study: definitions, resuming after kill -9, shards merged, GNU parallel and a
# real single-node Slurm (both skipped, never passed, where the tool is missing)
ml_add_cli_tests(study_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli_study.sh definition list
                 resume_after_kill changed_definition shards_merge parallel)
add_test(NAME study_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm.sh
         $<TARGET_FILE:microlift> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(study_slurm PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
set_tests_properties(study_cli.parallel PROPERTIES SKIP_RETURN_CODE 77)
