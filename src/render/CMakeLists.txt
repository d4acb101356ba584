# The off-screen renderer: abstract scene (no GL), GL drawing through OSMesa, PNG writer.
# OSMesa is not linked: it is opened at run time (dlopen), so the program runs without it.
pkg_check_modules(OSMESA REQUIRED osmesa) # headers at build time only

# the glider mesh, compiled in so frames can be made with no files at hand
set(ML_MESH ${PROJECT_SOURCE_DIR}/assets/mesh/ash26e.obj)
set(ML_MESH_C ${CMAKE_CURRENT_BINARY_DIR}/mesh_builtin.c)
file(READ ${ML_MESH} mesh_hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," mesh_bytes "${mesh_hex}")
file(WRITE ${ML_MESH_C}.tmp "/* Generated from assets/mesh/ash26e.obj: do not edit. */\n"
  "extern const char mlv_builtin_mesh_obj[];\n"
  "const char mlv_builtin_mesh_obj[] = {${mesh_bytes}0x00};\n")
file(COPY_FILE ${ML_MESH_C}.tmp ${ML_MESH_C} ONLY_IF_DIFFERENT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ML_MESH})

add_library(mlrender STATIC
  scene.c font.c mesh.c osmesa.c draw.c png_writer.c recorder.c video.c
  ${ML_MESH_C})
# users see include/ (mlrender.h) only; render_internal.h (GL-free), render_gl.h and
# gl_table.h (the GL half) are the renderer's own
target_include_directories(mlrender PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${OSMESA_INCLUDE_DIRS})
# the abstract scene and its helpers know no GL: gl_table.h refuses to compile in them
set_source_files_properties(scene.c font.c mesh.c png_writer.c recorder.c video.c
                            PROPERTIES COMPILE_DEFINITIONS MLR_GL_FREE)
target_link_libraries(mlrender PUBLIC mlsim mlpng Threads::Threads ${CMAKE_DL_LIBS} m)
