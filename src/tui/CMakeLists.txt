# The terminal front end: keymap, stick, key scripts, flight session, screen model,
# instruments and layout (no curses), and the curses backend (curses.c, the only file that
# includes curses) with the real-time loop.
pkg_check_modules(NCURSES REQUIRED IMPORTED_TARGET ncursesw)
# the out-the-window view (view.c): the renderer's scene into half-block cells, or through
# libchafa into sixel / kitty graphics (libchafa also knows the terminals)
pkg_check_modules(CHAFA REQUIRED IMPORTED_TARGET chafa)
add_library(mltui STATIC
  keymap.c stick.c keyscript.c flight.c coach.c record.c screen.c draw.c curses.c loop.c
  modes_help.c hud.c view.c tone.c)
target_include_directories(mltui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mltui PUBLIC mlsim mlrender mlaudio PRIVATE PkgConfig::NCURSES PkgConfig::CHAFA)
