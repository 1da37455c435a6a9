# A plug-in built as a user builds one: seatbench installed to a scratch prefix, the example
# compiled by the C compiler against the installed header alone, then listed and run by the
# installed command. Run by CTest ("plugin: ..."):
#   cmake -DBUILD=<build dir> -DSOURCE=<repository> -DCC=<C compiler> -DSCRATCH=<dir> -P user_build.cmake
file(REMOVE_RECURSE ${SCRATCH})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${SCRATCH} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
foreach(installed bin/seatbench include/seatbench_plugin.h)
  if(NOT EXISTS ${SCRATCH}/${installed})
    message(FATAL_ERROR "not installed: ${installed}")
  endif()
endforeach()
execute_process(COMMAND ${CC} -O2 -shared -fPIC -I${SCRATCH}/include ${SOURCE}/examples/plugin/linear_damper_plugin.c
                        -o ${SCRATCH}/my_law.so
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the example does not compile against the installed header alone: ${err}")
endif()
execute_process(COMMAND ${SCRATCH}/bin/seatbench run --plugin ${SCRATCH}/my_law.so --controllers passive,plugin_linear_damper
                        --scenarios hil_sine --duration 6 --out ${SCRATCH}/out
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "plugin_linear_damper")
  message(FATAL_ERROR "the installed seatbench did not run the plug-in (${rc}): ${out} ${err}")
endif()
file(READ ${SCRATCH}/out/metrics.csv metrics)
if(NOT metrics MATCHES ",plugin_linear_damper,mr,")
  message(FATAL_ERROR "no plugin_linear_damper run in metrics.csv")
endif()
file(REMOVE_RECURSE ${SCRATCH})
message(STATUS "the plug-in built against the installed header ran")
