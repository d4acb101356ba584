# The audio variometer: the synthesizer measured from its samples (GSL's FFT, zero
# crossings), WAV files; replay's WAV and the video's audio track (audio.sh); the live tone
# from a PulseAudio server started for the test (live.sh).
if(ML_WITH_RENDER)
  ml_add_test_binary(test_audio SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_audio.c
                     LIBS mlaudio PkgConfig::GSL)
endif()
if(ML_WITH_TUI)
  foreach(case wav_twice wav_keys wav_bad video_track)
    add_test(NAME audio.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/audio.sh
             $<TARGET_FILE:microlift> ${case})
    # the videos are drawn with OSMesa, which keeps its records to the end (not ours)
    set_tests_properties(audio.${case} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      TIMEOUT 300 ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/src/render/lsan.supp:print_suppressions=0")
  endforeach()
endif()
if(ML_WITH_TUI)
  # the live tone from a PulseAudio server started for the test: skipped (exit 77) where none
  # can start; real time in a terminal, so not under the sanitizers
  foreach(case sink_tone climb_beeps no_server fly_video)
    add_test(NAME audio.live.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live.sh
             $<TARGET_FILE:microlift> ${case})
    set_tests_properties(audio.live.${case} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS nosanitize)
  endforeach()
endif()
