# The command line as a library (the seatbench binary and the Python module both run it) and
# the binary itself.
add_library(seatbench_cli STATIC cli_main.cpp cli_common.cpp cli_study.cpp
  cmd_baseline.cpp cmd_calibrate.cpp cmd_compare.cpp cmd_damper.cpp cmd_history.cpp cmd_identify.cpp
  cmd_list.cpp cmd_merge.cpp cmd_realtime.cpp cmd_robust.cpp cmd_run.cpp cmd_tune.cpp)
add_library(seatbench::cli ALIAS seatbench_cli)
target_link_libraries(seatbench_cli PUBLIC seatbench::bench_regression CLI11::CLI11
  PRIVATE seatbench_warnings seatbench_cold)
# `seatbench --version`
set_source_files_properties(cli_main.cpp PROPERTIES COMPILE_DEFINITIONS SEATBENCH_VERSION="${PROJECT_VERSION}")
add_executable(seatbench main.cpp)
target_link_libraries(seatbench PRIVATE seatbench::cli seatbench_warnings seatbench_cold)
# the binary stays at build/bench/seatbench, where the README and dev.sh point
set_target_properties(seatbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
