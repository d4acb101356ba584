# ml_add_test_binary(target SOURCES a.c b.c LIBS lib...): one binary per area; every
# TEST(name) found in its sources is registered with ctest on its own as target.name,
# so a failure names the test that failed.
function(ml_add_test_binary target)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${target} ${T_SOURCES} ${PROJECT_SOURCE_DIR}/tests/test_main.c)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE ${T_LIBS})
  foreach(src IN LISTS T_SOURCES)
    get_filename_component(abs "${src}" ABSOLUTE)
    file(STRINGS "${abs}" lines REGEX "^TEST\\([A-Za-z0-9_]+\\)")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${abs}")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^TEST\\(([A-Za-z0-9_]+)\\).*" "\\1" name "${line}")
      add_test(NAME ${target}.${name} COMMAND ${target} ${name})
      set_tests_properties(${target}.${name} PROPERTIES
        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} LABELS "${T_LABELS}" TIMEOUT 600
        SKIP_RETURN_CODE 77)
    endforeach()
  endforeach()
endfunction()

# ml_add_cli_tests(prefix script case...): one ctest per case of a shell script run as
# `bash script BIN CASE` from the top of the repository, as prefix.case. Plotting commands
# run in them: PLplot's driver loader and fontconfig keep their allocations until exit (not
# ours), so LeakSanitizer is told of them.
function(ml_add_cli_tests prefix script)
  foreach(c IN LISTS ARGN)
    add_test(NAME ${prefix}.${c} COMMAND bash ${script} $<TARGET_FILE:microlift> ${c}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${prefix}.${c} PROPERTIES TIMEOUT 300 ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/src/plot/lsan.supp:print_suppressions=0")
  endforeach()
endfunction()

# every folder of tests with a CMakeLists.txt (sim, cli, tui, render, ...)
file(GLOB ML_TEST_DIRS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(f IN LISTS ML_TEST_DIRS)
  get_filename_component(d "${f}" DIRECTORY)
  get_filename_component(name "${d}" NAME)
  if(name STREQUAL "tui" AND NOT ML_WITH_TUI)
    continue() # the terminal flight is not built
  endif()
  add_subdirectory(${d})
endforeach()
