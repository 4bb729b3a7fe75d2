// Unit conversions at the edges: files hold degrees and km/h where people write them; code holds SI.
#pragma once

#include <numbers>

namespace interceptor {

constexpr double DegToRad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / std::numbers::pi; }
constexpr double KmhToMps(double kmh) { return kmh / 3.6; }
constexpr double kGravity = 9.80665;  // [m/s^2]

}  // namespace interceptor
