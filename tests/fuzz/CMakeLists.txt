# SPDX-License-Identifier: MIT
# Mutation fuzzing of every input parser (fuzz_parsers.cpp; seeds in corpus/): a few hundred cases per parser in the
# default suite, 10 000 per parser with the label fuzz (ctest -L fuzz). A fixed seed: the same cases every run.
add_executable(fuzz_parsers fuzz_parsers.cpp)
target_link_libraries(fuzz_parsers PRIVATE dpm_scene)
target_include_directories(fuzz_parsers PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME fuzz_parsers COMMAND fuzz_parsers ${PROJECT_SOURCE_DIR} 300)
set_tests_properties(fuzz_parsers PROPERTIES TIMEOUT 120)
add_test(NAME fuzz_parsers_10000 COMMAND fuzz_parsers ${PROJECT_SOURCE_DIR} 10000)
set_tests_properties(fuzz_parsers_10000 PROPERTIES LABELS fuzz TIMEOUT 3600)

# The analyse program on inputs the readers refuse (refused/, written by hand): exit status 2, one line naming the
# file, the line, the field and the value, nothing written.
set(E ${PROJECT_SOURCE_DIR}/tests/expect_error.sh)
add_test(NAME analyse_refuses_nan COMMAND ${E} analyse_refuses_nan
         "impact-nan.log line 4: column 'F_base' nan is not a finite number$"
         -- $<TARGET_FILE:analyse> reduce ${CMAKE_CURRENT_SOURCE_DIR}/refused/impact-nan.log --out @TMP@/reduce.json)
add_test(NAME analyse_refuses_index COMMAND ${E} analyse_refuses_index
         "index.fstat line 4: i '2.5' is not a whole number; allowed: \\[0, 2147483647\\]$"
         -- $<TARGET_FILE:analyse> reduce ${CMAKE_CURRENT_SOURCE_DIR}/refused/index.fstat --out @TMP@/reduce.json)
