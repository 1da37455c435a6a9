# Jobs, whole: a job's settings and results folder (job), the matrix jobs of run and reproduce
# (matrix_job), the studies' jobs (study_jobs), interruption, resume, shards and merge. The
# command line and the Python module call them.
add_library(seatbench_bench_jobs STATIC damper_job.cpp identify_job.cpp interrupt.cpp points_job.cpp job.cpp matrix_job.cpp realtime_job.cpp resume.cpp
  shard.cpp study_jobs.cpp)
add_library(seatbench::bench_jobs ALIAS seatbench_bench_jobs)
target_link_libraries(seatbench_bench_jobs PUBLIC seatbench::bench_results seatbench::bench_report
  PRIVATE seatbench_warnings seatbench_cold)
