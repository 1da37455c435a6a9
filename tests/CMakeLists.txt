# One Catch2 executable per source folder, tests/<folder>/*.cpp, discovered by CTest.
function(seatbench_test_suite folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(target seatbench_tests_${folder})
  # catch_discover_tests splits a test name at ';' into two CTest tests that match nothing
  # and pass without running
  foreach(source IN LISTS ARG_SOURCES)
    file(STRINGS ${source} bad REGEX "TEST_CASE\\(\"[^\"]*;")
    if(bad)
      message(FATAL_ERROR "${folder}/${source}: a test name with ';' never runs under CTest: ${bad}")
    endif()
  endforeach()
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
