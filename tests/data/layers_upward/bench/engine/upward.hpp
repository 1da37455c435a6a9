#pragma once
// a fixture for tests/layers_test.cmake: an engine header that includes the command line
#include "bench/cli/cli.hpp"
