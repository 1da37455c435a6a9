# Users' input files read bounded and non-blocking, and numbers as text (the lowest library:
# no dependency)
add_library(seatbench_io STATIC csv.cpp format.cpp input_file.cpp write_fd.cpp)
add_library(seatbench::io ALIAS seatbench_io)
target_link_libraries(seatbench_io PUBLIC seatbench_root PRIVATE seatbench_warnings)
