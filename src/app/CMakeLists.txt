# The command line: main.c dispatches to one cmd_*.c per command (the table is in main.c);
# the commands of a front end are built with it (ML_WITH_TUI, ML_WITH_RENDER, ML_WITH_PLOT).
add_executable(microlift main.c util.c options.c cmd_sim.c cmd_trim.c cmd_polar.c
               cmd_derivatives.c cmd_optimize.c cmd_modes.c cmd_uvlm.c cmd_lessons.c
               lesson_store.c cmd_study.c study_def.c study_point.c study_cache.c study_steady.c study_run.c
               study_out.c)
target_link_libraries(microlift PRIVATE mlsim)
if(ML_WITH_RENDER)
  target_sources(microlift PRIVATE cmd_render.c traj_csv.c)
  target_link_libraries(microlift PRIVATE mlrender mlaudio)
endif()
if(ML_WITH_TUI)
  target_sources(microlift PRIVATE cmd_fly.c cmd_replay.c app_frames.c app_audio.c)
  target_link_libraries(microlift PRIVATE mltui)
endif()
if(ML_WITH_PLOT)
  target_link_libraries(microlift PRIVATE mlplot)
endif()
foreach(opt ML_WITH_TUI ML_WITH_RENDER ML_WITH_PLOT)
  if(${opt})
    target_compile_definitions(microlift PRIVATE ${opt}=1)
  else()
    target_compile_definitions(microlift PRIVATE ${opt}=0)
  endif()
endforeach()
