add_library(seatbench_bench_regression STATIC
  baseline.cpp
  compare.cpp
  compare_html.cpp
  history.cpp
  regression_jobs.cpp
)
add_library(seatbench::bench_regression ALIAS seatbench_bench_regression)
target_link_libraries(seatbench_bench_regression PUBLIC seatbench::bench_jobs PRIVATE seatbench_warnings seatbench_cold)
