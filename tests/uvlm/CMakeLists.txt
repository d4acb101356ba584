# The unsteady vortex-lattice solver (src/sim/include/microlift/core/uvlm.h) and microlift uvlm. The convergence test
# runs a 1024-panel case (several seconds optimised, minutes under the sanitizers): nosanitize,
# with a fast variant.
ml_add_test_binary(test_uvlm SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_uvlm.c LIBS mlsim)
set_tests_properties(test_uvlm.fig2_mesh_convergence PROPERTIES LABELS nosanitize)
ml_add_cli_tests(uvlm_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh run csv_plot chi_uvlm bad_input)
