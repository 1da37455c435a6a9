add_library(seatbench_scenarios STATIC
  hil_bench.cpp
  iso7096.cpp
  rng.cpp
  road.cpp)
add_library(seatbench::scenarios ALIAS seatbench_scenarios)
target_link_libraries(seatbench_scenarios
  PUBLIC seatbench::plant seatbench::damper seatbench::analysis seatbench_root
  PRIVATE seatbench_warnings)
