# build facts, refreshed on every build
set(BUILD_INFO_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_info_generated.cpp)
add_custom_target(seatbench_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${BUILD_INFO_CPP}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${BUILD_INFO_CPP}
  COMMENT "build info")

# embedded parameter presets: every presets/<name>.json compiled in as a string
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

add_library(seatbench_bench_engine STATIC
  batch_kernel.cpp
  batch_kernel_avx2.cpp
  batch_kernel_avx512.cpp
  batch_kernel_sse2.cpp
  build_info.cpp
  config.cpp
  isolated_run.cpp
  memory.cpp
  metrics.cpp
  parallel.cpp
  preset.cpp
  run_record.cpp
  scenario_catalog.cpp
  simulation.cpp
  ${BUILD_INFO_CPP}
  ${PRESET_DATA_CPP})
add_library(seatbench::bench_engine ALIAS seatbench_bench_engine)
# the batch kernels (batch_kernel.hpp), each for its instruction set and chosen at run time;
# the whole project is compiled without fused multiply-add (top CMakeLists.txt). On their own, not in
# a unity file (a shared inline function must not be compiled for AVX). -Wno-psabi: clang warns
# that 16-double vectors pass differently with and without AVX-512; every function taking one has
# internal linkage (batch_kernel_impl.hpp's Tag), so no call crosses translation units
# (capped: a -march in CMAKE_CXX_FLAGS must not lift the narrower kernels to AVX-512)
set(SEATBENCH_KERNEL_FLAGS_sse2 -msse2 -mno-avx)
set(SEATBENCH_KERNEL_FLAGS_avx2 -mavx2 -mno-avx512f)
set(SEATBENCH_KERNEL_FLAGS_avx512 -mavx512f)
foreach(isa sse2 avx2 avx512)
  set_source_files_properties(batch_kernel_${isa}.cpp PROPERTIES
    COMPILE_OPTIONS "${SEATBENCH_KERNEL_FLAGS_${isa}};-Wno-psabi"
    SKIP_UNITY_BUILD_INCLUSION ON)
endforeach()
add_dependencies(seatbench_bench_engine seatbench_build_info)
target_link_libraries(seatbench_bench_engine
  PUBLIC seatbench::controllers seatbench::scenarios seatbench::analysis seatbench::io
  PRIVATE seatbench_warnings)

if(SEATBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(seatbench_micro micro_benchmarks.cpp)
  target_link_libraries(seatbench_micro PRIVATE seatbench::bench_engine benchmark::benchmark seatbench_warnings)
  # the example plug-in's law is measured beside the same law built in (plug-in call overhead)
  add_dependencies(seatbench_micro linear_damper_plugin)
  target_compile_definitions(seatbench_micro PRIVATE SEATBENCH_EXAMPLE_PLUGIN="$<TARGET_FILE:linear_damper_plugin>")
  set_target_properties(seatbench_micro PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
