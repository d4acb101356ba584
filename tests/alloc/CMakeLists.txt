# Allocation failures: the library's allocations go through a counting allocator that fails
# the N-th one (--wrap: the calls in our static libraries, not those inside shared ones).
if(TARGET mltui AND TARGET mlrender)
  ml_add_test_binary(test_alloc SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_alloc.c
                     LIBS mltui mlrender mlsim)
  target_link_options(test_alloc PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc
                      -Wl,--wrap=realloc -Wl,--wrap=gsl_rng_alloc
                      -Wl,--wrap=gsl_multiroot_fsolver_alloc)
endif()
