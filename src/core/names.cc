#include "core/detections.h"
#include "core/vehicle.h"

namespace interceptor {

const char* ToString(DetectionClass c) {
  switch (c) {
    case DetectionClass::kUav: return "uav";
    case DetectionClass::kBall: return "ball";
    case DetectionClass::kBalloon: return "balloon";
    case DetectionClass::kLandingPad: return "landing_pad";
  }
  return "?";
}

const char* ToString(FlightMode m) {
  switch (m) {
    case FlightMode::kVelocity: return "velocity";
    case FlightMode::kTakeoff: return "takeoff";
    case FlightMode::kLand: return "land";
    case FlightMode::kHold: return "hold";
  }
  return "?";
}

}  // namespace interceptor
