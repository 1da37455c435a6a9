add_library(seatbench_bench_report STATIC
  gnuplot.cpp
  headline.cpp
  html_report.cpp
  realtime_report.cpp
  tables.cpp
  text_table.cpp
)
add_library(seatbench::bench_report ALIAS seatbench_bench_report)
target_link_libraries(seatbench_bench_report PUBLIC seatbench::bench_realtime PRIVATE seatbench_warnings seatbench_cold)
