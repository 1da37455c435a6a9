seatbench_test_suite(scenarios
  SOURCES
    rng_test.cpp
    road_test.cpp
    iso_road_test.cpp
    iso7096_test.cpp
    road_csv_test.cpp
  LIBS seatbench::scenarios)
