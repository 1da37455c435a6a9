seatbench_test_suite(plant
  SOURCES
    quarter_seat_model_test.cpp
    rk4_test.cpp
    reference_model_test.cpp
    half_vehicle_test.cpp
    linear_covariance_test.cpp
    dt_halving_test.cpp
    end_stop_test.cpp
    platform_test.cpp
  LIBS seatbench::plant seatbench::scenarios seatbench::controllers seatbench::analysis seatbench::bench_engine)
