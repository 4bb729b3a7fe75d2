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

namespace {

// The draws come in a fixed order, the one campaigns have always made them in: a point's z, then
// y, then x (randomize_test pins seeds' draws).
double Draw(Rng& rng, const RandomRange& r) { return rng.Uniform(r.lo, r.hi); }
Vec3 DrawZyx(Rng& rng, const RandomBox<3>& b) {
  const double z = rng.Uniform(b.lo.z(), b.hi.z());
  const double y = rng.Uniform(b.lo.y(), b.hi.y());
  return Vec3(rng.Uniform(b.lo.x(), b.hi.x()), y, z);
}
Vec3 DrawXyz(Rng& rng, const RandomBox<3>& b) {
  const double x = rng.Uniform(b.lo.x(), b.hi.x());
  const double y = rng.Uniform(b.lo.y(), b.hi.y());
  return Vec3(x, y, rng.Uniform(b.lo.z(), b.hi.z()));
}

// The path's shape, size, centre and orientation, each unless kept. Two shapes to choose from
// take one Bernoulli draw (the first on true), as the default distribution always has.
void DrawPath(Rng& rng, const RandomizeConfig& c, FigureEightParams& p) {
  if (c.shapes) {
    const std::vector<PathShape>& shapes = *c.shapes;
    if (shapes.size() == 2)
      p.shape = rng.Bernoulli(0.5) ? shapes[0] : shapes[1];
    else if (shapes.size() > 2)
      p.shape = shapes[static_cast<size_t>(rng.UniformInt(0, static_cast<int>(shapes.size()) - 1))];
    else
      p.shape = shapes.front();
  }
  if (c.length) p.length = Draw(rng, *c.length);
  if (c.width) p.width = Draw(rng, *c.width);
  if (p.shape == PathShape::kRacetrack && (c.shapes || c.length || c.width))
    p.length = std::max(p.length, 2.1 * p.width);
  if (c.center) p.center = DrawZyx(rng, *c.center);
  if (c.orientation_deg) {
    const Vec3 deg = DrawXyz(rng, *c.orientation_deg);  // yaw, pitch, roll
    p.orientation = {DegToRad(deg.x()), DegToRad(deg.y()), DegToRad(deg.z())};
  }
}

// The speed schedule, the balloons, the wind and the starts, each unless kept.
void DrawTheRest(Rng& rng, const RandomizeConfig& c, Scenario& s) {
  if (c.speed_schedule) {
    const double slow = Draw(rng, c.speed_schedule->slow), fast = Draw(rng, c.speed_schedule->fast);
    s.target.speed_schedule = {{c.speed_schedule->switch_s, std::round(slow * 10) / 10},
                               {s.duration, std::round(fast * 10) / 10}};
  }
  if (c.balloons_random) {
    s.balloons.random = true;
    s.balloons.positions.clear();
  }
  if (c.wind) {
    const double wind = Draw(rng, c.wind->speed), dir = rng.Uniform(0, 2 * std::numbers::pi);
    s.wind.mean = Vec3(wind * std::cos(dir), wind * std::sin(dir), 0);
    s.wind.gust = Draw(rng, c.wind->gust);
  }
  if (c.start_jitter)
    for (UavConfig& u : s.uavs) {
      const double dy = rng.Uniform(-*c.start_jitter, *c.start_jitter);
      u.start += Vec2(rng.Uniform(-*c.start_jitter, *c.start_jitter), dy);
    }
}

}  // namespace

Scenario RandomizeScenario(const Scenario& base, std::uint64_t seed) {
  Rng rng = Rng(seed).Fork("campaign");
  for (int attempt = 0; attempt < kMaxDraws; ++attempt) {
    Scenario s = base;
    s.seed = seed;
    DrawPath(rng, base.randomize, s.target.path);
    DrawTheRest(rng, base.randomize, s);
    try {
      ValidateScenario(s, "randomized");  // the geometry holds, and the balloons are drawn from the seed
      return s;
    } catch (const InputError&) {
    }
  }
  throw InputError(
      "randomize: could not draw a valid randomized scenario from the base scenario (its randomize block)");
}

}  // namespace interceptor
