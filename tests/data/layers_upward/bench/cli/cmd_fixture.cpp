// a fixture for tests/layers_test.cmake: a command that reaches past the jobs into the engine
#include "bench/cli/cli.hpp"
#include "bench/engine/simulation.hpp"
