add_library(seatbench_bench_studies STATIC
  calibration.cpp
  evaluation.cpp
  matrix.cpp
  matrix_file.cpp
  robust.cpp
  tune.cpp
)
add_library(seatbench::bench_studies ALIAS seatbench_bench_studies)
target_link_libraries(seatbench_bench_studies PUBLIC seatbench::bench_report PRIVATE seatbench_warnings)
