# The layers the build enforces: each library's users see its public header only. Each case
# compiles a probe with the include directories a user of the target gets.
set(ml_check ${CMAKE_CURRENT_SOURCE_DIR}/check_include.sh)
function(ml_layer_test name target header expect)
  add_test(NAME layers.${name}
           COMMAND bash ${ml_check} ${CMAKE_C_COMPILER} ${header} ${expect}
                   "-I$<JOIN:$<TARGET_PROPERTY:${target},INTERFACE_INCLUDE_DIRECTORIES>,;-I>"
           COMMAND_EXPAND_LISTS)
endfunction()
ml_layer_test(sim_public mlsim microlift.h ok)
ml_layer_test(sim_internal_private mlsim internal.h unreachable)
ml_layer_test(sim_inifile_private mlsim inifile.h unreachable)
ml_layer_test(sim_embedded_private mlsim embedded.h unreachable)
ml_layer_test(sim_core_private mlsim internal_core.h unreachable)
ml_layer_test(sim_io_private mlsim internal_io.h unreachable)
if(TARGET mlrender)
  ml_layer_test(render_public mlrender mlrender.h ok)
  ml_layer_test(render_internal_private mlrender render_internal.h unreachable)
  ml_layer_test(render_gl_private mlrender render_gl.h unreachable)
  ml_layer_test(render_gl_table_private mlrender gl_table.h unreachable)
endif()
if(TARGET mlaudio)
  ml_layer_test(audio_public mlaudio mlaudio.h ok)
  # the simulation library knows nothing of the audio vario
  ml_layer_test(sim_has_no_audio mlsim mlaudio.h unreachable)
endif()
# the simulation library's four layers (core < io < flight < analyses): includes, the symbols
# each object file takes from the others, and which layer defines what a part header declares
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layers.sim_folders
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_sim_layers.py
                 ${PROJECT_SOURCE_DIR}/src/sim ${CMAKE_NM} $<TARGET_OBJECTS:mlsim>
         COMMAND_EXPAND_LISTS)
# the check itself reports a planted violation of each kind (it can fail)
add_test(NAME layers.sim_folders_self_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_sim_layers.py --self-test)
