# The flight-dynamics library: no terminal, no GL. Depends on GSL and inih only.
set(ML_EMBEDDED
  scenarios/gust-practice.ini scenarios/calm-glide.ini scenarios/paper-case1.ini
  scenarios/paper-case2.ini scenarios/paper-case3.ini scenarios/lateral-gradient.ini
  scenarios/sharp-gust.ini scenarios/thermal.ini
  scenarios/lesson-1-turns.ini scenarios/lesson-2-crossing.ini scenarios/lesson-3-square.ini
  scenarios/lesson-4-slip.ini scenarios/lesson-5-sharp-edge.ini scenarios/lesson-6-ghost-case2.ini
  scenarios/lesson-7-ghost-case3.ini
  assets/ghosts/lesson-6-ghost-case2.csv assets/ghosts/lesson-7-ghost-case3.csv
  assets/aircraft/ash26e.ini assets/aero/ash26e_table1.csv
  studies/paper-claims.ini studies/m33-sweep.ini)
ml_embed_files(${CMAKE_CURRENT_BINARY_DIR}/embedded.c ${ML_EMBEDDED})

add_library(mlsim STATIC
  error.c mathu.c atmosphere.c aero.c wind.c dynamics.c step.c batch.c tangent.c session.c glide_trim.c trim.c
  polar.c inifile.c outfile.c aircraft.c model.c scenario.c controls.c control_spline.c optimize.c csv.c score.c
  modes.c uvlm.c uvlm_fig2.c rotary.c handling.c lesson.c
  ${CMAKE_CURRENT_BINARY_DIR}/embedded.c)
# users see include/ (microlift.h) only; internal.h, inifile.h and embedded.h are the
# library's own, so including them from another target fails to compile
target_include_directories(mlsim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# optimize.c: NLopt (SLSQP) and threads for the finite-difference gradients
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET GLOBAL nlopt)
target_link_libraries(mlsim PUBLIC PkgConfig::GSL PkgConfig::INIH PkgConfig::NLOPT Threads::Threads m)
# the step is the hot path of every command: -O3 (bits do not change with the level:
# -ffp-contract=off and no -ffast-math keep every floating-point operation in order)
target_compile_options(mlsim PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
