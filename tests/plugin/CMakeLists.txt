# The plug-in loader (controllers/plugin.hpp) over the example plug-in and one test plug-in per
# way of breaking include/seatbench_plugin.h (test_plugins.c, PLUGIN_VARIANT).
set(variants no_symbol abi builtin_name duplicate bad_json checks)
set(plugin_targets linear_damper_plugin)
foreach(variant IN LISTS variants)
  list(FIND variants ${variant} index)
  math(EXPR number "${index} + 1")
  set(target test_plugin_${variant})
  add_library(${target} MODULE test_plugins.c)
  set_target_properties(${target} PROPERTIES PREFIX "" C_STANDARD 11 C_STANDARD_REQUIRED ON)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_compile_definitions(${target} PRIVATE PLUGIN_VARIANT=${number})
  list(APPEND plugin_targets ${target})
endforeach()
seatbench_test_suite(plugin CLI
  SOURCES plugin_test.cpp
  LIBS seatbench::bench_studies seatbench::bench_results)
add_dependencies(seatbench_tests_plugin ${plugin_targets})
target_compile_definitions(seatbench_tests_plugin PRIVATE
  SEATBENCH_PLUGIN_DIR="$<TARGET_FILE_DIR:test_plugin_checks>"
  SEATBENCH_EXAMPLE_PLUGIN="$<TARGET_FILE:linear_damper_plugin>")
add_test(NAME "plugin: a plug-in compiled against the installed header runs in the installed seatbench"
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DCC=${CMAKE_C_COMPILER} -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/user_build
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/user_build.cmake)
set_tests_properties("plugin: a plug-in compiled against the installed header runs in the installed seatbench"
  PROPERTIES ${SEATBENCH_TEST_PROPERTIES})
