// Fixture for the layering test: a law header that reaches up into sim,
// which check_layers.cmake must refuse.
#pragma once
#include "common/exact_number.h"
#include "sim/kenken_model.h"
