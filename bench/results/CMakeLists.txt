add_library(seatbench_bench_results STATIC
  atomic_output.cpp
  folder_lock.cpp
  results_io.cpp
  run_journal.cpp
)
add_library(seatbench::bench_results ALIAS seatbench_bench_results)
target_link_libraries(seatbench_bench_results PUBLIC seatbench::bench_engine seatbench::io PRIVATE seatbench_warnings seatbench_cold)
