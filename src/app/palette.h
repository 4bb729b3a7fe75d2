// One palette for the tasks and one for the vehicles, for every view of a run (the MCAP scene;
// tests/app/palette_test.cc keeps the colours distinct).
#pragma once

#include <cstddef>

#include "msgs/vocabulary.h"

namespace interceptor {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0-1
};

// Each task its own colour; idle and hold greys.
Rgb TaskColor(TaskKind k);
// The vehicles in scenario order, from a qualitative palette (Okabe-Ito, readable by the colour-blind).
Rgb VehicleColor(std::size_t index);

}  // namespace interceptor
