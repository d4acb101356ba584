# mlplot: figures of line plots and shaded fields written to PNG (PLplot, pngcairo device).
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(mlplot STATIC plot.c)
target_include_directories(mlplot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mlplot PUBLIC PkgConfig::PLPLOT Threads::Threads m)
