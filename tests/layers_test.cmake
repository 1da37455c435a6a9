# Keeps the include graph one-way: every quoted project include of a source file in ROOT
# must name its own folder or one below it. Run by CTest ("layers: ..."):
#   cmake -DROOT=<repository> -P tests/layers_test.cmake
# Fails listing each offending line (file:line: include), and on any source placed directly
# in bench/ (its code lives in the sub-folders).
if(NOT ROOT)
  message(FATAL_ERROR "layers_test.cmake: pass -DROOT=<repository root>")
endif()

# each folder, lowest first, with the project folders it may include besides itself
set(layer_folders io plant damper controllers scenarios analysis
    bench/engine bench/realtime bench/studies bench/results bench/report bench/jobs bench/regression bench/cli)
set(allowed_io "")
set(allowed_plant io)
set(allowed_damper plant io)
set(allowed_controllers plant damper io)
set(allowed_scenarios plant damper analysis io)
set(allowed_analysis "")
set(allowed_bench/engine plant damper controllers scenarios analysis io)
# the bench rooms branch: realtime, studies and results each sit on engine alone; report
# renders studies and realtime; jobs orchestrate report and results; regression and cli on top
set(allowed_bench/realtime ${allowed_bench/engine} bench/engine)
set(allowed_bench/studies ${allowed_bench/engine} bench/engine)
set(allowed_bench/results ${allowed_bench/engine} bench/engine)
set(allowed_bench/report ${allowed_bench/engine} bench/engine bench/realtime bench/studies)
set(allowed_bench/jobs ${allowed_bench/report} bench/report bench/results)
set(allowed_bench/regression ${allowed_bench/jobs} bench/jobs)
set(allowed_bench/cli ${allowed_bench/regression} bench/regression)

set(violations "")
foreach(folder IN LISTS layer_folders)
  file(GLOB sources ${ROOT}/${folder}/*.hpp ${ROOT}/${folder}/*.cpp)
  foreach(source IN LISTS sources)
    file(STRINGS ${source} lines REGEX "^#include \"")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" header "${line}")
      # the folder the header lives in (bench/<sub> for bench)
      string(REGEX MATCH "^(bench/[a-z_]+|[a-z_]+)/" dir "${header}")
      string(REGEX REPLACE "/$" "" dir "${dir}")
      list(FIND layer_folders "${dir}" known)
      if(known EQUAL -1 OR dir STREQUAL folder)
        continue()
      endif()
      list(FIND allowed_${folder} "${dir}" ok)
      if(ok EQUAL -1)
        file(RELATIVE_PATH rel ${ROOT} ${source})
        set(may "${allowed_${folder}}")
        list(JOIN may ", " may)
        if(may STREQUAL "")
          set(may "no other folder")
        endif()
        list(APPEND violations "${rel}: includes ${header} (${folder} may include ${may})")
      endif()
    endforeach()
  endforeach()
endforeach()

# a command file declares options and calls one function below: it includes the command line's
# own headers, the jobs and the regression tools, nothing deeper
file(GLOB commands ${ROOT}/bench/cli/cmd_*.cpp)
foreach(source IN LISTS commands)
  file(STRINGS ${source} lines REGEX "^#include \"")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" header "${line}")
    if(NOT header MATCHES "^bench/(cli|jobs|regression)/")
      file(RELATIVE_PATH rel ${ROOT} ${source})
      list(APPEND violations "${rel}: includes ${header} (a command file includes bench/cli, bench/jobs and bench/regression only)")
    endif()
  endforeach()
endforeach()

file(GLOB loose ${ROOT}/bench/*.hpp ${ROOT}/bench/*.cpp)
foreach(source IN LISTS loose)
  file(RELATIVE_PATH rel ${ROOT} ${source})
  list(APPEND violations "${rel}: bench/ holds sub-folders only; put the file in the one it belongs to")
endforeach()

if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "includes that go up the layers (docs/layout.md):\n  ${text}")
endif()
message(STATUS "layers: every include goes down or sideways")
