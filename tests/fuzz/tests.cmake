# Replays fuzz/corpus and fuzz/regressions (the libFuzzer harnesses themselves build only with
# -DOBSCURA_FUZZ=ON, see scripts/fuzz), and checks each finding's answer (fuzz_findings_test).
obscura_test(fuzz_regression_tests fuzz/fuzz_regression_test.cpp fuzz/fuzz_findings_test.cpp
             ${PROJECT_SOURCE_DIR}/fuzz/lsan_suppressions.cpp)
target_include_directories(fuzz_regression_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
target_compile_definitions(fuzz_regression_tests PRIVATE OBSCURA_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz")
