# The code's own rules that a compiler does not check: the function-length check
# (scripts/check-function-length.sh: no function over 80 lines) on functions made to measure.
add_test(NAME style.function_length_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/function_length.sh
                 ${PROJECT_SOURCE_DIR}/scripts/check-function-length.sh)
