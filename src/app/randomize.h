// Scenarios drawn around a base one, for campaigns and for datasets from many seeds.
#pragma once

#include <cstdint>

#include "core/scenario.h"

namespace interceptor {

// The target path's shape, centre, size and orientation, the speed schedule, balloon positions,
// wind and start positions, drawn from `seed` until the scenario validates. Throws InputError
// when no valid draw is found.
Scenario RandomizeScenario(const Scenario& base, std::uint64_t seed);

}  // namespace interceptor
