add_library(seatbench_bench_studies STATIC
  calibration.cpp
  evaluation.cpp
  frontier.cpp
  headline_ranking.cpp
  identify.cpp
  identify_points.cpp
  matrix.cpp
  matrix_file.cpp
  paper_reference.cpp
  passive_seat.cpp
  robust.cpp
  seat_rig_reference.cpp
  tune.cpp
)
add_library(seatbench::bench_studies ALIAS seatbench_bench_studies)
target_link_libraries(seatbench_bench_studies PUBLIC seatbench::bench_engine PRIVATE seatbench_warnings)
