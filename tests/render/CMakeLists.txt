# renderer tests: pixels from OSMesa (C), and the command line (render.sh)
if(TARGET mlrender)
  # OSMesa keeps its framebuffer records until exit (not ours): see src/render/lsan.supp
  set(ML_RENDER_LSAN
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/src/render/lsan.supp:print_suppressions=0")
  ml_add_test_binary(test_render SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_render.c
                     LIBS mlrender mlsim PkgConfig::PNG)
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/test_render.c ML_RENDER_TESTS REGEX "^TEST\\(")
  foreach(line IN LISTS ML_RENDER_TESTS)
    string(REGEX REPLACE "^TEST\\(([A-Za-z0-9_]+)\\).*" "\\1" name "${line}")
    set_tests_properties(test_render.${name} PROPERTIES ENVIRONMENT "${ML_RENDER_LSAN}")
  endforeach()
  add_executable(render_pngcheck pngcheck.c)
  target_link_libraries(render_pngcheck PRIVATE PkgConfig::PNG)
  foreach(case render_command same_frames_two_processes unwritable_folder full_disk
          killed_mid_run missing_osmesa bad_input replay_frames video video_no_ffmpeg
          video_killed compare force_arrow hostile_csv optimize_video)
    add_test(NAME render.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render.sh
             $<TARGET_FILE:microlift> $<TARGET_FILE:render_pngcheck> ${case})
    set_tests_properties(render.${case} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         TIMEOUT 300 ENVIRONMENT "${ML_RENDER_LSAN}")
  endforeach()
  # 301 frames of 1280x720 (about 10 s alone, more on a loaded machine): not under ASan;
  # render.compare runs the same drawing of two flights on small frames there
  set_tests_properties(render.optimize_video PROPERTIES LABELS nosanitize)
endif()
