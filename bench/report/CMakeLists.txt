add_library(seatbench_bench_report STATIC
  gnuplot.cpp
  headline.cpp
  figures.cpp
  svg.cpp
  html_report.cpp
  identify_report.cpp
  points_report.cpp
  residual_figures.cpp
  listing.cpp
  realtime_report.cpp
  run_plot.cpp
  study_tables.cpp
  tables.cpp
  text_table.cpp
)
add_library(seatbench::bench_report ALIAS seatbench_bench_report)
target_link_libraries(seatbench_bench_report PUBLIC seatbench::bench_studies seatbench::bench_realtime PRIVATE seatbench_warnings seatbench_cold)
