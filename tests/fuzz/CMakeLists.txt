# Fuzz targets for the parsers. By default each is linked with fuzz_driver.c and run by
# ctest on its seeds and a few thousand deterministic mutations; with -DML_FUZZ=ON (clang)
# they link libFuzzer for coverage-guided runs: ./fuzz_scenario -max_total_time=60 CORPUS
set(ML_FUZZ_ITER 3000)
function(ml_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;SEEDS" ${ARGN})
  if(ML_FUZZ)
    add_executable(${name} ${F_SOURCES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    add_executable(${name} ${F_SOURCES} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/fuzz_driver.c)
    # a crash or sanitizer report on malformed input fails this test
    add_test(NAME fuzz.${name} COMMAND ${name} ${ML_FUZZ_ITER} ${F_SEEDS})
    set_tests_properties(fuzz.${name} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 600)
  endif()
  target_link_libraries(${name} PRIVATE ${F_LIBS})
endfunction()

file(GLOB ML_SCENARIO_SEEDS ${PROJECT_SOURCE_DIR}/scenarios/*.ini)
ml_fuzz_target(fuzz_scenario SOURCES fuzz_scenario.c LIBS mlsim
  SEEDS ${ML_SCENARIO_SEEDS} ${PROJECT_SOURCE_DIR}/assets/aircraft/ash26e.ini)
ml_fuzz_target(fuzz_tables SOURCES fuzz_tables.c LIBS mlsim
  SEEDS ${PROJECT_SOURCE_DIR}/assets/aero/ash26e_table1.csv
        ${CMAKE_CURRENT_SOURCE_DIR}/seeds/law.csv ${CMAKE_CURRENT_SOURCE_DIR}/seeds/nodes.csv)
# the lesson results reader is the command line's own (src/app), built in with its header
ml_fuzz_target(fuzz_lesson_store
  SOURCES fuzz_lesson_store.c ${PROJECT_SOURCE_DIR}/src/app/lesson_store.c LIBS mlsim
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/lessons.txt)
target_include_directories(fuzz_lesson_store PRIVATE ${PROJECT_SOURCE_DIR}/src/app)
target_compile_definitions(fuzz_lesson_store PRIVATE ML_WITH_TUI=0 ML_WITH_RENDER=0 ML_WITH_PLOT=0)
if(TARGET mlrender)
  ml_fuzz_target(fuzz_mesh SOURCES fuzz_mesh.c LIBS mlrender
    SEEDS ${PROJECT_SOURCE_DIR}/assets/mesh/ash26e.obj)
  # render's trajectory CSV reader (src/app, built in with its header); seeds: sim --csv of
  # paper-case2 and gust-practice, and a file of the required columns only
  ml_fuzz_target(fuzz_traj_csv
    SOURCES fuzz_traj_csv.c ${PROJECT_SOURCE_DIR}/src/app/traj_csv.c LIBS mlrender mlsim
    SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/traj_case2.csv
          ${CMAKE_CURRENT_SOURCE_DIR}/seeds/traj_gust.csv
          ${CMAKE_CURRENT_SOURCE_DIR}/seeds/traj_old.csv)
  target_include_directories(fuzz_traj_csv PRIVATE ${PROJECT_SOURCE_DIR}/src/app)
endif()
if(TARGET mltui)
  file(GLOB ML_KEY_SEEDS ${PROJECT_SOURCE_DIR}/tests/tui/*.keys ${CMAKE_CURRENT_SOURCE_DIR}/seeds/*.keys)
  if(ML_KEY_SEEDS)
    ml_fuzz_target(fuzz_keyscript SOURCES fuzz_keyscript.c LIBS mltui mlsim SEEDS ${ML_KEY_SEEDS})
  endif()
endif()
