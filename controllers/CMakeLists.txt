add_library(seatbench_controllers STATIC
  actuation.cpp
  add.cpp
  controller.cpp
  external_law.cpp
  fuzzy_smc.cpp
  groundhook.cpp
  hybrid_skyhook_groundhook.cpp
  lqr_clipped.cpp
  on_off.cpp
  plugin.cpp
  registry.cpp
  sh_add.cpp
  skyhook_continuous.cpp
  skyhook_onoff.cpp
  tracking.cpp)
add_library(seatbench::controllers ALIAS seatbench_controllers)
target_link_libraries(seatbench_controllers
  PUBLIC seatbench::plant seatbench::damper nlohmann_json::nlohmann_json
  PRIVATE seatbench_warnings ${CMAKE_DL_LIBS})
# the plug-in interface, include/seatbench_plugin.h (installed with the binary)
target_include_directories(seatbench_controllers PUBLIC ${PROJECT_SOURCE_DIR}/include)
