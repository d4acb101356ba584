# renderer tests: pixels from OSMesa (C), and the command line (render.sh)
if(TARGET mlrender)
  ml_add_test_binary(test_render SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_render.c
                     LIBS mlrender mlsim PkgConfig::PNG)
  add_executable(render_pngcheck pngcheck.c)
  target_link_libraries(render_pngcheck PRIVATE PkgConfig::PNG)
  foreach(case render_command same_frames_two_processes unwritable_folder full_disk
          killed_mid_run missing_osmesa bad_input replay_frames)
    add_test(NAME render.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render.sh
             $<TARGET_FILE:microlift> $<TARGET_FILE:render_pngcheck> ${case})
    set_tests_properties(render.${case} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         TIMEOUT 300)
  endforeach()
endif()
