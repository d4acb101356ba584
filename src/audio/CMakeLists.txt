# The audio variometer: the tone synthesizer, WAV files, the live player. PulseAudio's
# simple API is not linked: player.c opens libpulse-simple at run time (dlopen), so only its
# header is needed here (libpulse-dev) and the program runs without it.
pkg_check_modules(PULSE_SIMPLE REQUIRED libpulse-simple) # headers at build time only
add_library(mlaudio STATIC tone.c wav.c player.c)
target_include_directories(mlaudio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${PULSE_SIMPLE_INCLUDE_DIRS})
target_link_libraries(mlaudio PUBLIC mlsim Threads::Threads ${CMAKE_DL_LIBS} m)
