seatbench_test_suite(damper
  SOURCES
    mr_tanh_damper_test.cpp
    inverse_model_test.cpp
    forward_models_test.cpp
    identification_test.cpp
    model_fit_test.cpp
    points_fit_test.cpp
    pso_test.cpp
    rig_data_test.cpp
  LIBS seatbench::damper seatbench::scenarios)

# the identify and damper commands run the real binary
seatbench_test_suite(damper_cli CLI SOURCES damper_cli_test.cpp LIBS seatbench_root)

# identify --points and identify's residual figures run the real binary
seatbench_test_suite(damper_points_cli CLI SOURCES points_cli_test.cpp LIBS seatbench_root)
