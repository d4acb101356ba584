# The terminal flight: library tests (no terminal), replay and command-line tests (the real
# binary, headless), and tests in a real pseudo-terminal (tmux).
ml_add_test_binary(test_tui SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_tui.c LIBS mltui)
# the out-the-window view's cells (OSMesa and libchafa, no terminal); OSMesa keeps its
# framebuffer records to the end (src/render/lsan.supp)
ml_add_test_binary(test_view SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_view.c LIBS mltui)
foreach(name cockpit_view_sky_above_ground_and_bank_tilts_horizon view_without_osmesa_says_what_to_install
             graphics_output_is_one_image_in_its_protocol half_blocks_are_the_picture_libchafa_fits
             chase_view_shows_the_microlift_force)
  set_tests_properties(test_view.${name} PROPERTIES ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/src/render/lsan.supp:print_suppressions=0")
endforeach()
ml_add_test_binary(test_lessons SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_lessons.c LIBS mltui)
# what counts as a lesson's result: the session's practice rule and the results file
# (src/app/lesson_store.c, built in as the fuzz target builds it)
ml_add_test_binary(test_lesson_results SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_lesson_results.c
                   ${PROJECT_SOURCE_DIR}/src/app/lesson_store.c LIBS mlsim)
target_include_directories(test_lesson_results PRIVATE ${PROJECT_SOURCE_DIR}/src/app)
target_compile_definitions(test_lesson_results PRIVATE ML_WITH_TUI=0 ML_WITH_RENDER=0
                           ML_WITH_PLOT=0)
# tui_script_tests(script prefix labels case...): one ctest prefix.case a case of a shell
# script here, run as `bash script BIN CASE` from the top of the repository ("" : no labels)
function(tui_script_tests script prefix labels)
  foreach(case IN LISTS ARGN)
    add_test(NAME ${prefix}.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:microlift> ${case})
    set_tests_properties(${prefix}.${case} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         LABELS "${labels}" TIMEOUT 300)
  endforeach()
endfunction()
tui_script_tests(replay.sh tui.replay "" golden bad_scripts usage no_terminal lessons
                 stop_reasons)
# In tmux: the real terminal. Labelled nosanitize: ncurses keeps its allocations to the end
# of the process, which the leak checker reports, and the timing of a sanitized binary in a
# pseudo-terminal is not what these tests are about. The replay tests above cover the same
# input path and screen, unlabelled.
find_program(TMUX_EXECUTABLE tmux)
if(TMUX_EXECUTABLE)
  tui_script_tests(tmux.sh tui.tmux nosanitize start_keys help quit too_small sigterm sigint mouse
                    mouse_tmux_term lesson_kept_sighup lesson_kept_sigterm lesson_kept_pane_killed
                    lesson_copy_is_practice record_names_video)
  # the out-the-window view in the terminal, in the sanitized build too: view.sh collects
  # the sanitizers' reports from files (the pane closes with the program) and fails on any
  tui_script_tests(view.sh tui.view "" level bank modes resize no_osmesa)
  # the graphics views in a real terminal on Xvfb (sixel in xterm -ti vt340, kitty's protocol
  # in kitty on Mesa's software OpenGL), keys through xdotool, the screen from xwd dumps:
  # skipped (77) where those are missing or kitty cannot open its window
  foreach(case sixel_keys hangup hangup_no_signal)
    add_test(NAME tui.view.xterm_${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/xterm.sh $<TARGET_FILE:microlift> ${case})
    set_tests_properties(tui.view.xterm_${case} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
  foreach(case keys hangup hangup_no_signal)
    add_test(NAME tui.view.kitty_${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/xterm.sh $<TARGET_FILE:microlift> kitty_${case})
    set_tests_properties(tui.view.kitty_${case} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         TIMEOUT 420 SKIP_RETURN_CODE 77)
  endforeach()
  # the lessons in a real terminal: a scripted pilot passes every one (about 150 s of wall
  # time, the lessons' own), hands-off fails every one (at x8); test_lessons flies the same
  # rules headless, fast, under the sanitizers too. The newcomer (a careful first-timer's
  # late and coarse rules, one press at a time) passes lessons 1-3 (130 s of wall time)
  find_program(PYTHON3_EXECUTABLE python3)
  if(PYTHON3_EXECUTABLE)
    foreach(mode pilot hands-off newcomer)
      add_test(NAME tui.tmux.lessons_${mode}
               COMMAND ${PYTHON3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lessons.py
                       $<TARGET_FILE:microlift> ${mode})
      set_tests_properties(tui.tmux.lessons_${mode} PROPERTIES
                           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} LABELS nosanitize TIMEOUT 600)
    endforeach()
  endif()
endif()
