# One Catch2 executable per source folder, tests/<folder>/*.cpp, discovered by CTest.
function(seatbench_test_suite folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(target seatbench_tests_${folder})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} Catch2::Catch2WithMain seatbench_warnings)
  target_compile_definitions(${target} PRIVATE
    SEATBENCH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  catch_discover_tests(${target} TEST_PREFIX "${folder}: " PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(plant)
add_subdirectory(damper)
add_subdirectory(controllers)
add_subdirectory(scenarios)
add_subdirectory(analysis)
add_subdirectory(bench)
