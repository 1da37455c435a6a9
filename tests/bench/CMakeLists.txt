seatbench_test_suite(bench
  SOURCES bad_input_test.cpp calibration_test.cpp config_test.cpp hil_test.cpp matrix_file_test.cpp matrix_test.cpp cli_test.cpp compare_test.cpp history_test.cpp html_report_test.cpp metrics_test.cpp resume_test.cpp preset_test.cpp shard_test.cpp tune_test.cpp
  LIBS seatbench::bench)
# the CLI tests run the real binary
add_dependencies(seatbench_tests_bench seatbench)
target_compile_definitions(seatbench_tests_bench PRIVATE SEATBENCH_CLI="$<TARGET_FILE:seatbench>")
