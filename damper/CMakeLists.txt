add_library(seatbench_damper STATIC
  mr_tanh_damper.cpp
  inverse_model.cpp)
add_library(seatbench::damper ALIAS seatbench_damper)
target_link_libraries(seatbench_damper PUBLIC seatbench::plant PRIVATE seatbench_warnings)
