# mlplot: figures of line plots and shaded fields written to PNG (PLplot's memcairo device,
# encoded by mlpng).
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(mlplot STATIC plot.c)
target_include_directories(mlplot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mlplot PUBLIC PkgConfig::PLPLOT mlpng Threads::Threads m)
