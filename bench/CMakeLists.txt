# The `seatbench` command, one library per sub-folder, each linking only the ones below it
# (README "Layout"; tests/layers_test.cmake keeps the includes one-way):
#   engine      one run: parameters, presets, scenario catalog, simulation loop, metrics
#   realtime    the paced loop: deadlines, the plant link (UDP) and the plant server
#   report      text tables, gnuplot figures, the HTML report
#   studies     jobs over many runs: matrix and matrix files, tune, calibrate, robust
#   results     results files: schema, writing and reading, atomic output, resume, merge
#   regression  compare, baseline, history
#   cli         the command line: one cmd_<name>.cpp per command, main
add_subdirectory(engine)
add_subdirectory(realtime)
add_subdirectory(report)
add_subdirectory(studies)
add_subdirectory(results)
add_subdirectory(regression)
add_subdirectory(cli)
