# The Python module `seatbench`: build/python/seatbench/ holds the native _seatbench extension
# (pybind11) and the package's pure-Python files; PYTHONPATH=build/python imports it.
# NO_EXTRAS: no LTO (the libraries are not built for it) and no stripping
pybind11_add_module(_seatbench MODULE NO_EXTRAS module.cpp)
target_link_libraries(_seatbench PRIVATE seatbench::cli seatbench_warnings seatbench_cold)
set_target_properties(_seatbench PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/seatbench)
foreach(file __init__.py __main__.py)
  configure_file(seatbench/${file} ${PROJECT_BINARY_DIR}/python/seatbench/${file} COPYONLY)
endforeach()
