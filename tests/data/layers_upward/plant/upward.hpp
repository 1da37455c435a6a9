#pragma once
// a fixture for tests/layers_test.cmake: the plant may include nothing of the project
#include "damper/mr_tanh_damper.hpp"
