#include "app/randomize.h"

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/rng.h"
#include "core/units.h"

namespace interceptor {

namespace {
constexpr int kMaxDraws = 50;  // attempts at a valid randomized scenario
}  // namespace

Scenario RandomizeScenario(const Scenario& base, std::uint64_t seed) {
  Rng rng = Rng(seed).Fork("campaign");
  for (int attempt = 0; attempt < kMaxDraws; ++attempt) {
    Scenario s = base;
    s.seed = seed;
    FigureEightParams& p = s.target.path;
    p.shape = rng.Bernoulli(0.5) ? PathShape::kLemniscate : PathShape::kRacetrack;
    p.length = rng.Uniform(44, 64);
    p.width = rng.Uniform(14, 22);
    if (p.shape == PathShape::kRacetrack) p.length = std::max(p.length, 2.1 * p.width);
    p.center = Vec3(rng.Uniform(-6, 6), rng.Uniform(-4, 4), rng.Uniform(8.5, 12));
    p.orientation = {DegToRad(rng.Uniform(-25, 25)), DegToRad(rng.Uniform(-8, 8)), DegToRad(rng.Uniform(-8, 8))};
    const double slow = rng.Uniform(2.5, 4.0), fast = rng.Uniform(6.0, 8.0);
    s.target.speed_schedule = {{420, std::round(slow * 10) / 10}, {s.duration, std::round(fast * 10) / 10}};
    s.balloons.random = true;
    s.balloons.positions.clear();
    const double wind = rng.Uniform(0, 3), dir = rng.Uniform(0, 2 * std::numbers::pi);
    s.wind.mean = Vec3(wind * std::cos(dir), wind * std::sin(dir), 0);
    s.wind.gust = rng.Uniform(0, 1.5);
    for (UavConfig& u : s.uavs) u.start += Vec2(rng.Uniform(-0.7, 0.7), rng.Uniform(-0.7, 0.7));
    try {
      ValidateScenario(s, "randomized");  // the geometry holds, and the balloons are drawn from the seed
      return s;
    } catch (const InputError&) {
    }
  }
  throw InputError("randomize: could not draw a valid randomized scenario from the base scenario");
}

}  // namespace interceptor
