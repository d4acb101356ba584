# command-line tests: each case of cli.sh is a ctest test
foreach(case help_and_version scenarios_and_show sim_csv_columns sim_bit_identical
        sim_set_override bad_scenario_file bad_options unwritable_output output_kinds
        stale_and_killed_temporaries damping_off_is_said
        progress_on_a_terminal controls_file
        ground_and_nonfinite blow_up_caught default_runs derivatives)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh
           $<TARGET_FILE:microlift> ${case})
  # output_kinds writes a plot: PLplot's driver loader and fontconfig keep their allocations
  # to the exit (not ours), as ml_add_cli_tests tells LeakSanitizer
  set_tests_properties(cli.${case} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 300
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/src/plot/lsan.supp:print_suppressions=0")
endforeach()
