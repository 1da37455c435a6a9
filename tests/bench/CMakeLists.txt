# One suite per bench/ sub-folder; CLI: the suite runs the real binary too.
seatbench_test_suite(bench/engine CLI
  SOURCES engine/batch_test.cpp engine/config_test.cpp engine/end_stop_run_test.cpp engine/frontier_covariance_test.cpp
          engine/frontier_test.cpp engine/metrics_test.cpp engine/plant_damper_test.cpp engine/preset_test.cpp
          engine/scenario_catalog_test.cpp
  LIBS seatbench::bench_engine)
seatbench_test_suite(bench/report CLI
  SOURCES report/headline_test.cpp report/html_report_test.cpp report/reproduce_test.cpp
  LIBS seatbench::bench_studies)  # the matrix makes the records the report is drawn from
seatbench_test_suite(bench/studies CLI
  SOURCES studies/calibration_test.cpp studies/hil_test.cpp studies/matrix_file_test.cpp
          studies/matrix_test.cpp studies/tune_test.cpp
  LIBS seatbench::bench_studies)
seatbench_test_suite(bench/results CLI
  SOURCES results/resume_test.cpp results/shard_test.cpp results/tidy_csv_test.cpp
  LIBS seatbench::bench_results)
seatbench_test_suite(bench/regression CLI
  SOURCES regression/compare_test.cpp regression/history_test.cpp
  LIBS seatbench::bench_regression)
seatbench_test_suite(bench/cli CLI
  SOURCES cli/bad_input_test.cpp cli/cli_test.cpp
  LIBS seatbench_root)
seatbench_test_suite(bench/realtime CLI
  SOURCES realtime/protocol_test.cpp realtime/realtime_test.cpp
  LIBS seatbench::bench_realtime)
