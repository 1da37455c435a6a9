add_library(seatbench_controllers STATIC
  actuation.cpp
  controller.cpp
  fuzzy_smc.cpp
  param_json.cpp
  registry.cpp
  tracking.cpp)
add_library(seatbench::controllers ALIAS seatbench_controllers)
target_link_libraries(seatbench_controllers
  PUBLIC seatbench::plant seatbench::damper nlohmann_json::nlohmann_json
  PRIVATE seatbench_warnings)
