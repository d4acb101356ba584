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

# The library in layers, each a folder, each seeing only itself and the layers below it:
#   core      physics and stepping (model, dynamics, step, trim, aero, wind, atmosphere, the vortex
#             lattice the geometric derivatives come from): no files, no INI
#   io        files: INI, scenarios, aircraft, control tables, trajectory CSV, lessons, outputs
#   flight    a flight session (end policy, lesson verdict, score)
#   analyses  polars, modes, handling, optimization, the Fig. 2 comparison
# Public headers: include/microlift/<layer>/*.h behind include/microlift.h; private ones live in
# their layer's folder. tests/layers checks includes and symbol references layer by layer.
set(ML_SIM_CORE core/error.c core/mathu.c core/text.c core/atmosphere.c core/aero.c core/wind.c
  core/dynamics.c core/step.c core/batch.c core/batch_pair.c core/tangent.c core/trim.c core/model.c core/control_spline.c
  core/uvlm.c core/rotary.c)
set(ML_SIM_IO io/inifile.c io/files.c io/outfile.c io/aircraft.c io/scenario.c io/controls.c io/csv.c
  io/lesson.c ${CMAKE_CURRENT_BINARY_DIR}/embedded.c)
set(ML_SIM_FLIGHT flight/session.c flight/score.c)
set(ML_SIM_ANALYSES analyses/polar.c analyses/modes.c analyses/handling.c
  analyses/optimize.c analyses/uvlm_fig2.c)
# the step, the tangent flights and the batch's lanes again for AVX2 and for AVX-512
# (step.c, tangent.c and batch.c say why; the same bits: -mavx2 does not bring FMA, and
# -ffp-contract=off would not fuse anyway)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  list(APPEND ML_SIM_CORE core/tangent_avx512.c core/batch_avx512.c core/step_avx512.c
    core/tangent_avx2.c core/batch_avx2.c core/step_avx2.c)
  # GCC's redundancy elimination (tree PRE, FRE) keeps a scalar's 16-lane splat, which it
  # merged from several products, in a temporary it writes lane by lane to memory and reads
  # back as two vectors (1200 scalar stores in deriv_tangent, each splat a failed store
  # forwarding); without them each product broadcasts in a register: a tangent flight costs
  # 3.8 flights instead of 5.3 (bench_tangent). Same operations, same bits.
  set(ml_tangent_wide_options -mavx512f)
  if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
    list(APPEND ml_tangent_wide_options -fno-tree-pre -fno-tree-fre)
  endif()
  set_source_files_properties(core/tangent_avx512.c PROPERTIES COMPILE_OPTIONS "${ml_tangent_wide_options}")
  set_source_files_properties(core/batch_avx512.c core/step_avx512.c PROPERTIES COMPILE_OPTIONS -mavx512f)
  set_source_files_properties(core/batch_avx2.c core/step_avx2.c PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mno-fma")
  set(ml_tangent_avx2_options -mavx2 -mno-fma)
  if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
    list(APPEND ml_tangent_avx2_options -fno-tree-pre -fno-tree-fre)
  endif()
  set_source_files_properties(core/tangent_avx2.c PROPERTIES COMPILE_OPTIONS "${ml_tangent_avx2_options}")
  set_source_files_properties(core/step.c PROPERTIES COMPILE_DEFINITIONS ML_STEP_AVX512=1)
  set_source_files_properties(core/tangent.c PROPERTIES COMPILE_DEFINITIONS ML_TANGENT_AVX512=1)
  set_source_files_properties(core/batch.c core/batch_avx512.c core/batch_avx2.c PROPERTIES COMPILE_DEFINITIONS ML_BATCH_AVX512=1)
  set(ml_wide_lanes ON)
endif()
add_library(mlsim STATIC ${ML_SIM_CORE} ${ML_SIM_IO} ${ML_SIM_FLIGHT} ${ML_SIM_ANALYSES})
if(ml_wide_lanes)
  # batch.c's eight-lane functions are static (their ABI concerns no other file; the file's
  # pragma says so), but link-time optimisation compiles them again at the link, where only
  # the link's options count
  target_link_options(mlsim INTERFACE -Wno-psabi)
endif()
# users see include/ (microlift.h and its parts) only; the private headers of a layer are seen
# by that layer and the ones above it, so a core file including an io header does not compile
target_include_directories(mlsim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set(ml_sim_dir ${CMAKE_CURRENT_SOURCE_DIR})
set_source_files_properties(${ML_SIM_CORE} PROPERTIES INCLUDE_DIRECTORIES "${ml_sim_dir}/core")
set_source_files_properties(${ML_SIM_IO} PROPERTIES INCLUDE_DIRECTORIES
                            "${ml_sim_dir}/io;${ml_sim_dir}/core")
set_source_files_properties(${ML_SIM_FLIGHT} PROPERTIES INCLUDE_DIRECTORIES
                            "${ml_sim_dir}/flight;${ml_sim_dir}/io;${ml_sim_dir}/core")
set_source_files_properties(${ML_SIM_ANALYSES} PROPERTIES INCLUDE_DIRECTORIES
  "${ml_sim_dir}/analyses;${ml_sim_dir}/flight;${ml_sim_dir}/io;${ml_sim_dir}/core")
# optimize.c: NLopt (SLSQP) and threads for the finite-difference gradients
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET GLOBAL nlopt)
target_link_libraries(mlsim PUBLIC PkgConfig::GSL PkgConfig::INIH PkgConfig::NLOPT Threads::Threads ${CMAKE_DL_LIBS} m)
# the step is the hot path of every command: -O3 (bits do not change with the level:
# -ffp-contract=off and no -ffast-math keep every floating-point operation in order)
target_compile_options(mlsim PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
# GCC merges the stages' zeroed vectors (a few hundred bytes of a lane record) into
# `rep stosq`, which costs tens of cycles to start on AMD Zen: a fifth of the batch's stages
# (perf). Small memsets become unrolled stores; large ones stay libc's memset. Same values.
if(CMAKE_C_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_compile_options(mlsim PRIVATE -mmemset-strategy=unrolled_loop:512:noalign,libcall:-1:noalign)
endif()
