# mlpng: RGBA buffers to PNG files (libpng), shared by the renderer's frames and the plots.
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET GLOBAL libpng)
add_library(mlpng STATIC png_encode.c)
target_include_directories(mlpng PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mlpng PUBLIC PkgConfig::PNG)
