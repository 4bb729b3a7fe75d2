#include "app/palette.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace interceptor {

Rgb TaskColor(TaskKind k) {
  switch (k) {
    case TaskKind::kIdle: return {0.60, 0.60, 0.60};
    case TaskKind::kTakeoff: return {0.55, 0.35, 0.75};
    case TaskKind::kExploreGrab: return {0.35, 0.70, 0.90};
    case TaskKind::kTrack: return {0.00, 0.45, 0.70};
    case TaskKind::kGrabStandby: return {0.80, 0.60, 0.70};
    case TaskKind::kGrab: return {0.84, 0.15, 0.16};
    case TaskKind::kExplorePop: return {0.94, 0.89, 0.26};
    case TaskKind::kPop: return {0.90, 0.60, 0.00};
    case TaskKind::kLand: return {0.00, 0.62, 0.45};
    case TaskKind::kHold: return {0.30, 0.30, 0.30};
  }
  return {0, 0, 0};
}

Rgb VehicleColor(std::size_t index) {
  static constexpr std::array<Rgb, 7> kOkabeIto = {Rgb{0.00, 0.45, 0.70}, Rgb{0.90, 0.60, 0.00}, Rgb{0.00, 0.62, 0.45},
                                                   Rgb{0.80, 0.47, 0.65}, Rgb{0.34, 0.71, 0.91}, Rgb{0.84, 0.37, 0.00},
                                                   Rgb{0.94, 0.89, 0.26}};
  return kOkabeIto[index % kOkabeIto.size()];
}

Rgb ClassColor(DetectionClass c) {
  switch (c) {
    case DetectionClass::kBall: return {0.95, 0.45, 0.1};
    case DetectionClass::kUav: return {0.2, 0.6, 1.0};
    case DetectionClass::kBalloon: return {0.85, 0.1, 0.5};
    case DetectionClass::kLandingPad: return {0.0, 0.62, 0.45};
  }
  return {1, 1, 1};
}

std::string Hex(const Rgb& c) {
  const auto byte = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  char out[8];
  std::snprintf(out, sizeof out, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return out;
}

EventMark EventMarkOf(const std::string& kind) {
  if (kind == "ball_in_basket") return EventMark::kCapture;
  if (kind == "balloon_burst") return EventMark::kPop;
  if (kind == "fault") return EventMark::kFault;
  for (const char* k : {"uav_collision", "crash", "geofence_breach", "net_contact", "ball_dropped"})
    if (kind == k) return EventMark::kSafety;
  return EventMark::kNone;
}

Rgb MarkColor(EventMark m) {
  switch (m) {
    case EventMark::kNone: return {0.45, 0.45, 0.45};
    case EventMark::kCapture: return {0.55, 0.0, 0.05};
    case EventMark::kPop: return {0.45, 0.25, 0.10};
    case EventMark::kFault: return {0.0, 0.0, 0.0};
    case EventMark::kSafety: return {0.55, 0.0, 0.55};
  }
  return {0, 0, 0};
}

std::string EventText(const nlohmann::json& event) {
  std::string text = event.value("kind", std::string());
  for (const auto& [k, v] : event.items())
    if (k != "t" && k != "kind" && k != "uav")
      text += " " + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  return text;
}

}  // namespace interceptor
