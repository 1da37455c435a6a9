add_library(seatbench_damper STATIC
  mr_tanh_damper.cpp
  inverse_model.cpp
  bingham_damper.cpp
  bouc_wen_damper.cpp
  registry.cpp
  identification.cpp
  least_squares.cpp
  model_fit.cpp
  model_selection.cpp
  pso.cpp
  rig_data.cpp
  rig_fit.cpp
  rig_synth.cpp
  points_fit.cpp
  savitzky_golay.cpp)
add_library(seatbench::damper ALIAS seatbench_damper)
target_link_libraries(seatbench_damper PUBLIC seatbench::plant seatbench::io PRIVATE seatbench_warnings)
