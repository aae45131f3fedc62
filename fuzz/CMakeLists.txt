# The fuzzing of the scenario path (issue 15): the properties (scenario_fuzz_check), replayed
# over fuzz/corpus, fuzz/regressions and the shipped scenarios by the test suite, and, with
# CELLMATRIX_LIBFUZZER (clang), the libFuzzer target scenario_fuzzer (`make libfuzzer`).
add_library(cellmatrix_fuzz_check STATIC scenario_fuzz_check.cpp)
target_include_directories(cellmatrix_fuzz_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cellmatrix_fuzz_check PUBLIC cellmatrix_scenario)

cellmatrix_add_test(fuzz_corpus_test LABEL fast SOURCES fuzz_corpus_test.cpp
                    LIBS cellmatrix_fuzz_check)

if(CELLMATRIX_LIBFUZZER)
  add_executable(scenario_fuzzer scenario_fuzzer.cpp)
  target_link_libraries(scenario_fuzzer PRIVATE cellmatrix_fuzz_check)
  target_compile_definitions(scenario_fuzzer
                             PRIVATE CELLMATRIX_FUZZ_INPUTS="${CMAKE_CURRENT_SOURCE_DIR}/inputs")
  target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
endif()
