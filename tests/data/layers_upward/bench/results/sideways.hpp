#pragma once
// a fixture for tests/layers_test.cmake: the store reaching into the studies, a sibling room
#include "bench/studies/matrix.hpp"
