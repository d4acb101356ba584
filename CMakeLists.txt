cmake_minimum_required(VERSION 3.20)
project(microlift VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(ML_WERROR "Treat warnings as errors" OFF)
option(ML_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Floating point must not change with the compiler's mood: replays are compared bit by bit.
# -fno-math-errno: nothing reads errno after a maths function, so sqrt is the one instruction,
# without the test and the library call that set errno for a negative argument (the same values:
# IEEE sqrt is correctly rounded either way).
add_compile_options(-ffp-contract=off -fno-fast-math -fno-math-errno -Wall -Wextra -Wshadow
                    -Wmissing-prototypes -Wstrict-prototypes -Wconversion -Wno-sign-conversion)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  # messages are cut to their buffers on purpose
  add_compile_options(-Wno-format-truncation)
endif()
option(ML_FUZZ "Link the fuzz targets (tests/fuzz) with libFuzzer (clang)" OFF)
if(ML_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
add_compile_definitions(_DEFAULT_SOURCE _POSIX_C_SOURCE=200809L)
if(ML_WERROR)
  add_compile_options(-Werror)
endif()
if(ML_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# link-time optimisation: the small vector helpers of src/sim/core/mathu.c inline into the step
# (ML_LTO=OFF for quicker development builds; the figures in the README are with it on)
option(ML_LTO "Link-time optimisation" ON)
include(CheckIPOSupported)
check_ipo_supported(RESULT ML_HAVE_IPO OUTPUT ipo_msg LANGUAGES C)
if(ML_HAVE_IPO AND ML_LTO AND NOT ML_SANITIZE)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)

include(cmake/embed.cmake)

# The front ends beside the library, each with its own dependencies. Without them the
# library and the headless commands (sim, trim, polar, optimize, scenarios, show) still
# build (tests/build checks it).
option(ML_WITH_TUI "The terminal flight: fly, replay (ncurses; needs ML_WITH_RENDER)" ON)
option(ML_WITH_RENDER "The off-screen renderer: render, --frames (OSMesa headers, libpng)" ON)
option(ML_WITH_PLOT "PNG figures: trim and polar --plot, optimize's plots.png (PLplot)" ON)
if(ML_WITH_TUI AND NOT ML_WITH_RENDER)
  message(FATAL_ERROR "ML_WITH_TUI needs ML_WITH_RENDER (fly and replay record PNG frames)")
endif()

enable_testing()
add_subdirectory(src/sim)
if(ML_WITH_PLOT OR ML_WITH_RENDER)
  add_subdirectory(src/png) # PNG encoding, for both
endif()
if(ML_WITH_PLOT)
  add_subdirectory(src/plot)
endif()
if(ML_WITH_RENDER)
  add_subdirectory(src/audio) # the sound of recordings and of the terminal flight
  add_subdirectory(src/render)
endif()
if(ML_WITH_TUI)
  add_subdirectory(src/tui)
endif()
add_subdirectory(src/app)
add_subdirectory(tests)
add_subdirectory(bench)
