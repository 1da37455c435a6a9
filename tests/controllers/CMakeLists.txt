seatbench_test_suite(controllers
  SOURCES
    actuation_test.cpp
    baselines_test.cpp
    force_law_test.cpp
    lyapunov_test.cpp
    registry_contract_test.cpp
    switching_fuzzy_test.cpp
    tunable_gains_test.cpp
  LIBS seatbench::controllers seatbench::bench_engine seatbench::scenarios)
