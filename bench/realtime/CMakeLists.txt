# The real-time loop: pacing and the operating system's real-time facilities, deadline
# statistics, the plant link's protocol and UDP socket, the paced loop and the plant server.
add_library(seatbench_bench_realtime STATIC deadline.cpp plant_link.cpp plant_server.cpp protocol.cpp realtime.cpp rt_thread.cpp
  udp.cpp)
add_library(seatbench::bench_realtime ALIAS seatbench_bench_realtime)
target_link_libraries(seatbench_bench_realtime PUBLIC seatbench::bench_engine PRIVATE seatbench_warnings)
if(SEATBENCH_BUILD_BENCHMARKS)
  # its benchmarks join seatbench_micro (bench/engine)
  target_sources(seatbench_micro PRIVATE realtime_benchmarks.cpp)
  target_link_libraries(seatbench_micro PRIVATE seatbench_bench_realtime)
endif()
