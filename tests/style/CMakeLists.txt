# The code's own rules that a compiler does not check: no function in src/ over 80 lines
# (scripts/check-function-length.sh), and that check itself on functions made to measure
# (80 lines pass, 81 fail).
add_test(NAME style.function_length
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-function-length.sh ${PROJECT_SOURCE_DIR}/src)
add_test(NAME style.function_length_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/function_length.sh
                 ${PROJECT_SOURCE_DIR}/scripts/check-function-length.sh)
