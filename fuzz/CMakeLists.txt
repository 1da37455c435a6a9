# One target per loader, fuzz_<name>, over the real library code. With SEATBENCH_BUILD_FUZZERS
# (clang) each links libFuzzer; otherwise each links replay_main.cpp and CTest replays the
# checked-in corpus tests/fuzz/corpus/<name>/ (regression inputs included).
set(SEATBENCH_FUZZ_TARGETS params_json matrix_json tolerances_json damper_json rig_csv road_csv link_datagram)
# the library each target's loader lives in
set(fuzz_lib_params_json seatbench::bench_engine)
set(fuzz_lib_matrix_json seatbench::bench_studies)
set(fuzz_lib_tolerances_json seatbench::bench_regression)
set(fuzz_lib_damper_json seatbench::bench_engine)
set(fuzz_lib_rig_csv seatbench::damper)
set(fuzz_lib_road_csv seatbench::scenarios)
set(fuzz_lib_link_datagram seatbench::bench_realtime)
if(NOT SEATBENCH_BUILD_FUZZERS)
  add_library(seatbench_fuzz_replay OBJECT replay_main.cpp)
  target_link_libraries(seatbench_fuzz_replay PRIVATE seatbench_warnings)
endif()
foreach(name IN LISTS SEATBENCH_FUZZ_TARGETS)
  set(target fuzz_${name})
  if(SEATBENCH_BUILD_FUZZERS)
    add_executable(${target} ${name}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    set(replay -runs=0)  # libFuzzer: run the corpus once, no fuzzing
  else()
    add_executable(${target} ${name}.cpp $<TARGET_OBJECTS:seatbench_fuzz_replay>)
    set(replay)
  endif()
  target_link_libraries(${target} PRIVATE ${fuzz_lib_${name}} seatbench_warnings)
  if(SEATBENCH_BUILD_TESTS)
    add_test(NAME "fuzz: corpus ${name}"
             COMMAND ${target} ${replay} ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${name})
  endif()
endforeach()
