obscura_test(cli_tests cli/cli_test.cpp cli/sparse_cli_test.cpp cli/registry_names_test.cpp cli/output_check_test.cpp cli/option_values_test.cpp cli/command_words_test.cpp cli/frame_option_test.cpp)
add_dependencies(cli_tests obscura)
obscura_test(study_cli_tests cli/study_cli_test.cpp)
add_dependencies(study_cli_tests obscura)
