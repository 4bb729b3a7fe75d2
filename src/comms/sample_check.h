// Every sample off the network is checked before it is trusted: finite numbers within physical
// bounds, enumerators in range, known senders, images whose size matches their data and the
// camera they claim. A refused sample is dropped and counted per claimed sender (SampleGate);
// it never reaches the autonomy or the simulator. Over DDS without security the sender is only
// what the sample says it is: the counts say who was named, not who sent it.
//
// Pure functions on the values the DDS types carry, so that they are tested without DDS
// (tests/comms/sample_check_test.cc) and fuzzed (fuzz/sample_check_fuzz.cc).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "core/detections.h"
#include "core/vehicle.h"
#include "msgs/messages.h"

namespace interceptor {

enum class SampleFault : std::uint8_t {
  kNonFinite,      // a NaN or an infinity
  kOutOfBounds,    // a number no vehicle, camera or arena has
  kUnknownSender,  // a vehicle this process does not know, or another vehicle's channel
  kBadEnum,        // an enumerator's value outside its range
  kImageSize,      // width x height x 3 is not the data's length, or beyond the camera's size
  kNotOwner,       // its writer's participant is not the one that owns the name it claims
};
inline constexpr SampleFault kLastSampleFault = SampleFault::kNotOwner;
const char* ToString(SampleFault f);

// The bounds a sample's numbers must lie within.
struct SampleBounds {
  double max_abs_coordinate_m = 1e4;  // [m] any position in W
  double max_speed_mps = 100;         // [m/s] any velocity (a command's is clamped to it)
  double max_yaw_rate_rps = 10;       // [rad/s] (a command's is clamped to it)
  double max_altitude_m = 500;        // [m] a take-off altitude (clamped to it)
  double max_abs_time_s = 1e7;        // [s] any stamp (simulated or mission time)
  double max_epoch_s = 1e10;          // [s] a master's epoch: [0, this] (wall clock, Unix epoch)
  int max_image_side_px = 8192;       // [px] an image's width or height
};

// An enumerator from its value on the wire: nullopt when it is outside [0, last].
template <typename E>
std::optional<E> EnumFromWire(std::int64_t v, E last) {
  if (v < 0 || v > static_cast<std::int64_t>(last)) return std::nullopt;
  return static_cast<E>(v);
}

// A vehicle command: non-finite numbers refuse it; a speed, yaw rate or take-off altitude beyond
// the bounds is clamped to them (the autopilot clamps again, to the vehicle's own limits).
std::optional<SampleFault> CheckCommand(VehicleCommand& cmd, const SampleBounds& b = {});
std::optional<SampleFault> CheckState(const VehicleState& s, const SampleBounds& b = {});
// A camera's intrinsics and pose as a sample claims them (sizes positive and within bounds).
std::optional<SampleFault> CheckCamera(const CameraIntrinsics& K, const Pose& X_WC, const SampleBounds& b = {});
std::optional<SampleFault> CheckDetections(const Detections& d, const SampleBounds& b = {});
// An image's claimed size against its data (3 bytes a pixel) and the bounds.
std::optional<SampleFault> CheckImageSize(std::int64_t width, std::int64_t height, std::uint64_t bytes,
                                          const SampleBounds& b = {});
std::optional<SampleFault> CheckMessage(const Message& m, const SampleBounds& b = {});

// Counts what it refuses, per claimed sender and fault; `known` empty: any sender is known.
class SampleGate {
 public:
  explicit SampleGate(std::set<std::string> known = {}) : known_(std::move(known)) {}
  // True when the sample may be used: no fault and a known sender. Otherwise counted.
  bool Admit(const std::string& sender, std::optional<SampleFault> fault);
  void Refuse(const std::string& sender, SampleFault fault) { ++refused_[sender][fault]; }
  bool Known(const std::string& sender) const { return known_.empty() || known_.count(sender) > 0; }
  const std::map<std::string, std::map<SampleFault, long>>& refused() const { return refused_; }
  long refused_total() const;

 private:
  std::set<std::string> known_;
  std::map<std::string, std::map<SampleFault, long>> refused_;
};

}  // namespace interceptor
