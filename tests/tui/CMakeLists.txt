# The terminal flight: library tests (no terminal), replay and command-line tests (the real
# binary, headless), and tests in a real pseudo-terminal (tmux).
ml_add_test_binary(test_tui SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_tui.c LIBS mltui)
foreach(case golden bad_scripts usage no_terminal)
  add_test(NAME tui.replay.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay.sh $<TARGET_FILE:microlift> ${case})
  set_tests_properties(tui.replay.${case} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       TIMEOUT 300)
endforeach()
