# build facts, refreshed on every build
set(BUILD_INFO_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(seatbench_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${BUILD_INFO_CPP}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${BUILD_INFO_CPP}
  COMMENT "build info")

# embedded parameter presets: every bench/presets/<name>.json compiled in as a string
file(GLOB SEATBENCH_PRESET_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/presets/*.json)
list(SORT SEATBENCH_PRESET_FILES)
set(SEATBENCH_PRESET_ENTRIES "")
foreach(preset_file IN LISTS SEATBENCH_PRESET_FILES)
  get_filename_component(preset_name ${preset_file} NAME_WE)
  file(READ ${preset_file} preset_text)
  string(APPEND SEATBENCH_PRESET_ENTRIES "    {\"${preset_name}\", R\"seatbench_preset(${preset_text})seatbench_preset\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${preset_file})
endforeach()
set(PRESET_DATA_CPP ${CMAKE_CURRENT_BINARY_DIR}/preset_data.cpp)
configure_file(preset_data.cpp.in ${PRESET_DATA_CPP} @ONLY)

add_library(seatbench_bench STATIC
  atomic_output.cpp
  baseline.cpp
  calibration.cpp
  compare.cpp
  config.cpp
  damper_model.cpp
  evaluation.cpp
  gnuplot.cpp
  history.cpp
  html_report.cpp
  interrupt.cpp
  matrix.cpp
  matrix_file.cpp
  metrics.cpp
  parallel.cpp
  preset.cpp
  report.cpp
  results_io.cpp
  resume.cpp
  robust.cpp
  scenario_catalog.cpp
  shard.cpp
  simulation.cpp
  text_table.cpp
  tune.cpp
  ${BUILD_INFO_CPP}
  ${PRESET_DATA_CPP})
add_library(seatbench::bench ALIAS seatbench_bench)
add_dependencies(seatbench_bench seatbench_build_info)
target_link_libraries(seatbench_bench
  PUBLIC seatbench::controllers seatbench::scenarios seatbench::analysis
  PRIVATE seatbench_warnings)

add_executable(seatbench main.cpp cli_common.cpp cli_study.cpp cmd_baseline.cpp cmd_calibrate.cpp cmd_compare.cpp cmd_history.cpp
  cmd_damper.cpp cmd_identify.cpp cmd_list.cpp cmd_merge.cpp cmd_robust.cpp cmd_run.cpp cmd_tune.cpp)
target_link_libraries(seatbench PRIVATE seatbench::bench CLI11::CLI11 seatbench_warnings)

if(SEATBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(seatbench_micro micro_benchmarks.cpp)
  target_link_libraries(seatbench_micro PRIVATE seatbench::bench benchmark::benchmark seatbench_warnings)
endif()
