# The `seatbench` command, one library per sub-folder, each a room with one job (README
# "Layout"; tests/layers_test.cmake keeps the includes to the graph):
#   engine      compute one run: parameters, presets, scenario catalog, simulation loop, metrics
#   realtime    the paced loop: deadlines, the plant link (UDP) and the plant server (-> engine)
#   studies     compute over many runs: matrix and matrix files, frontier, headline ranking, the
#               paper's values and the reproduction score, tune, calibrate, robust (-> engine)
#   results     store: the results schema, writing and reading it, CSV, atomic output (-> engine)
#   report      render: text tables, Markdown, gnuplot figures, the HTML report (-> studies, realtime)
#   jobs        orchestrate: a job's settings and folder, run, reproduce, tune and robust whole,
#               interruption, resume, shards and merge (-> report, results)
#   regression  compare, baseline, history (-> jobs)
#   cli         parse the command line: one cmd_<name>.cpp per command, main (-> regression)
add_subdirectory(engine)
add_subdirectory(realtime)
add_subdirectory(studies)
add_subdirectory(report)
add_subdirectory(results)
add_subdirectory(jobs)
add_subdirectory(regression)
add_subdirectory(cli)
