# One suite per bench/ sub-folder; CLI: the suite runs the real binary too.

# a C library `name` from `source` that the tests of `suite` preload (LD_PRELOAD) into the
# binary they run, its path given to them as the macro `define`
function(seatbench_preload_shim name source suite define)
  add_library(${name} MODULE ${source})
  set_target_properties(${name} PROPERTIES PREFIX "" C_STANDARD 11 C_STANDARD_REQUIRED ON)
  # never instrumented: it is preloaded into `timeout` too, which has no sanitizer runtime
  target_compile_options(${name} PRIVATE -fno-sanitize=all)
  target_link_options(${name} PRIVATE -fno-sanitize=all)
  target_link_libraries(${name} PRIVATE ${CMAKE_DL_LIBS})
  add_dependencies(${suite} ${name})
  target_compile_definitions(${suite} PRIVATE ${define}="$<TARGET_FILE:${name}>")
endfunction()

seatbench_test_suite(bench/engine CLI
  SOURCES engine/batch_test.cpp engine/config_test.cpp engine/end_stop_run_test.cpp
          engine/exponential_integrator_test.cpp engine/loop_delay_test.cpp engine/metrics_test.cpp engine/plant_damper_test.cpp engine/preset_test.cpp
          engine/scenario_catalog_test.cpp
  LIBS seatbench::bench_engine)
seatbench_test_suite(bench/report CLI
  SOURCES report/headline_test.cpp report/html_report_test.cpp report/reproduce_test.cpp
  LIBS seatbench::bench_report)
seatbench_test_suite(bench/studies CLI
  SOURCES studies/calibration_test.cpp studies/frontier_covariance_test.cpp studies/frontier_test.cpp
          studies/frontier_rig_test.cpp studies/passive_seat_test.cpp
          studies/hil_test.cpp studies/matrix_file_test.cpp
          studies/identify_test.cpp studies/matrix_test.cpp studies/tune_test.cpp
  LIBS seatbench::bench_report)  # tune_test checks the tune tables too
seatbench_test_suite(bench/results CLI
  SOURCES results/tidy_csv_test.cpp
  LIBS seatbench::bench_results)
seatbench_test_suite(bench/jobs CLI
  SOURCES jobs/resume_test.cpp jobs/shard_test.cpp
  LIBS seatbench::bench_jobs)
# faults at chosen writes, preloaded into seatbench by the durability tests
seatbench_preload_shim(test_fault_inject jobs/fault_inject.c seatbench_tests_bench_jobs SEATBENCH_FAULT_INJECT)
seatbench_test_suite(bench/regression CLI
  SOURCES regression/compare_test.cpp regression/history_test.cpp
  LIBS seatbench::bench_regression)
seatbench_test_suite(bench/cli CLI
  SOURCES cli/bad_input_test.cpp cli/cli_test.cpp cli/user_data_test.cpp
  LIBS seatbench_root)
# renameat2 without its flags, preloaded into seatbench by the user-data tests
seatbench_preload_shim(test_no_renameat2 cli/no_renameat2.c seatbench_tests_bench_cli SEATBENCH_NO_RENAMEAT2)
seatbench_test_suite(bench/realtime CLI
  SOURCES realtime/protocol_test.cpp realtime/realtime_test.cpp
  LIBS seatbench::bench_realtime)
# the documentation generated from the binary stays the binary's (tools/gen_docs.sh, docs/README.md
# "Generated pages"): the reference pages are regenerated into this build folder and compared with
# the committed ones; the headline blocks of README.md and docs/comparison.md must be
# docs/reference/headline.md's, generated from the current baseline and presets. Each failure names
# the file and the command that rewrites it.
add_test(NAME "docs: reference pages match the binary"
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/gen_docs.sh check-reference --bin $<TARGET_FILE:seatbench>
                 --scratch ${CMAKE_CURRENT_BINARY_DIR}/docs_check)
add_test(NAME "docs: the README headline is the generated one"
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/gen_docs.sh check-headline)
set_tests_properties("docs: reference pages match the binary" "docs: the README headline is the generated one"
  PROPERTIES ${SEATBENCH_TEST_PROPERTIES})
