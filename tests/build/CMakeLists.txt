# The build without the front ends: the library and the command line with the TUI, the
# renderer and the plots off, warnings as errors, configured and built beside this build;
# the lessons and their verdicts work there as in the full build. Only from a full build (the
# variant's own configure does not nest another).
if(ML_WITH_TUI AND ML_WITH_RENDER AND ML_WITH_PLOT)
  add_test(NAME build.headless
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/headless.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/variant-headless $<TARGET_FILE:microlift>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(build.headless PROPERTIES TIMEOUT 1500 LABELS slow)
endif()
