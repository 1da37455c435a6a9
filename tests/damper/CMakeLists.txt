seatbench_test_suite(damper
  SOURCES
    mr_tanh_damper_test.cpp
    inverse_model_test.cpp
  LIBS seatbench::damper seatbench::scenarios)
