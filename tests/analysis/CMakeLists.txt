seatbench_test_suite(analysis
  SOURCES
    biquad_test.cpp
    inference_test.cpp
    iso2631_test.cpp
    statistics_test.cpp
    welch_psd_test.cpp
  LIBS seatbench::analysis
)
