add_library(seatbench_plant STATIC
  parameter.cpp
  param_json.cpp
  plant_params.cpp
  quarter_seat_model.cpp
  reference_model.cpp
  exponential_step.cpp
  half_vehicle.cpp)
add_library(seatbench::plant ALIAS seatbench_plant)
target_link_libraries(seatbench_plant PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json seatbench::io seatbench_root PRIVATE seatbench_warnings)
