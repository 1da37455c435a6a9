# One Catch2 executable per source folder, tests/<folder>/*.cpp, discovered by CTest; a
# sub-folder (bench/engine) gives seatbench_tests_bench_engine and the prefix "bench/engine: ".
# every test writes its temporary files in the build tree (TMPDIR), never in the system
# temporary folder: a fixture empties the folder first, and the last test checks that the
# suite left nothing in the system's (tests/temp_folder.cmake)
set(SEATBENCH_TEST_TMP ${PROJECT_BINARY_DIR}/test-tmp)
if(DEFINED ENV{TMPDIR} AND NOT "$ENV{TMPDIR}" STREQUAL "")
  set(system_tmp "$ENV{TMPDIR}")
else()
  set(system_tmp /tmp)
endif()
add_test(NAME "tests: a fresh temporary folder in the build tree"
         COMMAND ${CMAKE_COMMAND} -DMODE=setup -DTMP=${SEATBENCH_TEST_TMP} -P ${CMAKE_CURRENT_SOURCE_DIR}/temp_folder.cmake)
set_tests_properties("tests: a fresh temporary folder in the build tree" PROPERTIES FIXTURES_SETUP seatbench_tmp)
add_test(NAME "tests: nothing left in the system temporary folder"
         COMMAND ${CMAKE_COMMAND} -DMODE=check -DTMP=${SEATBENCH_TEST_TMP} -DSYSTEM_TMP=${system_tmp}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/temp_folder.cmake)
set_tests_properties("tests: nothing left in the system temporary folder" PROPERTIES FIXTURES_CLEANUP seatbench_tmp)
# the properties every test has: its temporary folder, and the fixture that makes it
set(SEATBENCH_TEST_PROPERTIES ENVIRONMENT "TMPDIR=${SEATBENCH_TEST_TMP}" FIXTURES_REQUIRED seatbench_tmp)

function(seatbench_test_suite folder)
  cmake_parse_arguments(ARG "CLI" "" "SOURCES;LIBS" ${ARGN})
  string(REPLACE "/" "_" target_name ${folder})
  set(target seatbench_tests_${target_name})
  # catch_discover_tests splits a test name at ';' into two CTest tests that match nothing
  # and pass without running
  foreach(source IN LISTS ARG_SOURCES)
    file(STRINGS ${source} bad REGEX "TEST_CASE\\(\"[^\"]*;")
    if(bad)
      message(FATAL_ERROR "${folder}/${source}: a test name with ';' never runs under CTest: ${bad}")
    endif()
  endforeach()
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} Catch2::Catch2WithMain seatbench_warnings seatbench_cold)
  target_compile_definitions(${target} PRIVATE
    SEATBENCH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  # the sanitizer build registers every test but those tagged [accuracy]: a figure checked
  # against theory over long records or many fits, arithmetic that the sanitizers run 30-100
  # times slower and that the Release suite checks; their code runs under the sanitizers in the
  # shorter tests (docs/regression.md "CI stages")
  set(spec "")
  if(SEATBENCH_SANITIZE)
    set(spec TEST_SPEC "~[.]~[accuracy]")
  endif()
  catch_discover_tests(${target} ${spec} TEST_PREFIX "${folder}: " PROPERTIES TIMEOUT 600 ${SEATBENCH_TEST_PROPERTIES})
  # CLI: the suite runs the real binary (tests/bench/cli_runner.hpp)
  if(ARG_CLI)
    add_dependencies(${target} seatbench)
    target_compile_definitions(${target} PRIVATE SEATBENCH_CLI="$<TARGET_FILE:seatbench>")
  endif()
endfunction()

add_subdirectory(plant)
add_subdirectory(damper)
add_subdirectory(controllers)
add_subdirectory(scenarios)
add_subdirectory(analysis)
add_subdirectory(bench)
add_subdirectory(plugin)

# the Python module's pytest suite (tests/python), with Debian's pytest
if(TARGET _seatbench)
  add_test(NAME "python: pytest tests/python"
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties("python: pytest tests/python" PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED seatbench_tmp
    ENVIRONMENT "TMPDIR=${SEATBENCH_TEST_TMP};PYTHONPATH=${PROJECT_BINARY_DIR}/python;SEATBENCH_EXAMPLE_PLUGIN=$<TARGET_FILE:linear_damper_plugin>;SEATBENCH_EXAMPLES=${PROJECT_SOURCE_DIR}/examples/python;SEATBENCH_DEV_SH=${PROJECT_SOURCE_DIR}/dev.sh;SEATBENCH_CONFIGURED_TMPDIR=${system_tmp};SEATBENCH_BUILD_DIR=${PROJECT_BINARY_DIR};SEATBENCH_BUILD_TYPE=${CMAKE_BUILD_TYPE};SEATBENCH_WERROR=$<IF:$<BOOL:${SEATBENCH_WERROR}>,ON,OFF>")
endif()

# the include graph stays one-way (tests/layers_test.cmake); the fixture tree
# tests/data/layers_upward holds two upward includes, one between sibling rooms and a command
# reaching past the jobs, so the check is seen to fail on each
add_test(NAME "layers: includes go one way"
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.cmake)
add_test(NAME "layers: an upward include fails the check"
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/tests/data/layers_upward
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.cmake)
set_tests_properties("layers: an upward include fails the check" PROPERTIES
  PASS_REGULAR_EXPRESSION "plant/upward.hpp: includes damper/mr_tanh_damper.hpp.*bench/engine/upward.hpp: includes bench/cli/cli.hpp.*bench/results/sideways.hpp: includes bench/studies/matrix.hpp.*bench/cli/cmd_fixture.cpp: includes bench/engine/simulation.hpp \\(a command file")
