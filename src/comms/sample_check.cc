#include "comms/sample_check.h"

#include <algorithm>
#include <cmath>

#include "core/figure_eight.h"

namespace interceptor {

const char* ToString(SampleFault f) {
  switch (f) {
    case SampleFault::kNonFinite: return "non_finite";
    case SampleFault::kOutOfBounds: return "out_of_bounds";
    case SampleFault::kUnknownSender: return "unknown_sender";
    case SampleFault::kBadEnum: return "bad_enum";
    case SampleFault::kImageSize: return "image_size";
    case SampleFault::kNotOwner: return "not_owner";
  }
  return "?";
}

namespace {

bool Finite(double x) { return std::isfinite(x); }
template <typename M>
bool Finite(const Eigen::MatrixBase<M>& m) {
  return m.allFinite();
}

// The first fault of a list of checks, in order.
struct Faults {
  std::optional<SampleFault> first;
  Faults& If(bool bad, SampleFault f) {
    if (bad && !first) first = f;
    return *this;
  }
};

bool InArena(const Vec3& p_W, const SampleBounds& b) { return p_W.cwiseAbs().maxCoeff() <= b.max_abs_coordinate_m; }
bool TimeOk(double t, const SampleBounds& b) { return std::abs(t) <= b.max_abs_time_s; }
bool EpochOk(double epoch, const SampleBounds& b) { return epoch >= 0 && epoch <= b.max_epoch_s; }
bool SpeedOk(const Vec3& v_W, const SampleBounds& b) { return v_W.norm() <= b.max_speed_mps; }

// A point's faults (an absent point has none).
Faults& Point(Faults& f, const std::optional<Vec3>& p_W, const SampleBounds& b) {
  if (!p_W) return f;
  return f.If(!Finite(*p_W), SampleFault::kNonFinite).If(!InArena(*p_W, b), SampleFault::kOutOfBounds);
}

std::optional<SampleFault> Check(const UavStateMsg& m, const SampleBounds& b) {
  Faults f;
  f.If(!Finite(m.stamp) || !Finite(m.p_W) || !Finite(m.v_W) || !Finite(m.yaw), SampleFault::kNonFinite)
      .If(!TimeOk(m.stamp, b) || !InArena(m.p_W, b) || !SpeedOk(m.v_W, b), SampleFault::kOutOfBounds);
  return f.first;
}

std::optional<SampleFault> Check(const HeartbeatMsg& m, const SampleBounds& b) {
  return Faults()
      .If(!Finite(m.stamp) || !Finite(m.epoch), SampleFault::kNonFinite)
      .If(!TimeOk(m.stamp, b) || !EpochOk(m.epoch, b), SampleFault::kOutOfBounds)
      .first;
}

std::optional<SampleFault> Check(const TaskAssignmentMsg& m, const SampleBounds& b) {
  Faults f;
  f.If(!Finite(m.stamp) || !Finite(m.epoch), SampleFault::kNonFinite)
      .If(!TimeOk(m.stamp, b) || !EpochOk(m.epoch, b) || m.seq < 0, SampleFault::kOutOfBounds);
  return Point(f, m.point_W, b).first;
}

std::optional<SampleFault> Check(const TaskStatusMsg& m, const SampleBounds& b) {
  Faults f;
  f.If(!Finite(m.stamp), SampleFault::kNonFinite)
      .If(!TimeOk(m.stamp, b) || m.count < 0 || m.assignment_seq < 0, SampleFault::kOutOfBounds);
  return Point(f, m.point_W, b).first;
}

std::optional<SampleFault> Check(const TargetEstimateMsg& m, const SampleBounds& b) {
  Faults f;
  f.If(!Finite(m.stamp) || !Finite(m.p_W) || !Finite(m.v_W), SampleFault::kNonFinite)
      .If(!TimeOk(m.stamp, b) || !InArena(m.p_W, b) || !SpeedOk(m.v_W, b), SampleFault::kOutOfBounds);
  if (!m.path_valid) return f.first;
  f.If(!EnumFromWire(m.shape, PathShape::kRacetrack), SampleFault::kBadEnum)
      .If(!Finite(m.center_W) || !Finite(m.length) || !Finite(m.width) || !Finite(m.yaw) || !Finite(m.pitch) ||
              !Finite(m.roll) || !Finite(m.path_s),
          SampleFault::kNonFinite)
      .If(!InArena(m.center_W, b) || !(m.length > 0 && m.length <= 2 * b.max_abs_coordinate_m) ||
              !(m.width > 0 && m.width <= 2 * b.max_abs_coordinate_m),
          SampleFault::kOutOfBounds);
  return f.first;
}

}  // namespace

std::optional<SampleFault> CheckCommand(VehicleCommand& cmd, const SampleBounds& b) {
  if (!AllFinite(cmd)) return SampleFault::kNonFinite;
  if (!TimeOk(cmd.stamp, b)) return SampleFault::kOutOfBounds;
  const double speed = cmd.v_W.norm();
  if (speed > b.max_speed_mps) cmd.v_W *= b.max_speed_mps / speed;
  cmd.yaw_rate = std::clamp(cmd.yaw_rate, -b.max_yaw_rate_rps, b.max_yaw_rate_rps);
  cmd.takeoff_altitude = std::clamp(cmd.takeoff_altitude, 0.0, b.max_altitude_m);
  return std::nullopt;
}

std::optional<SampleFault> CheckState(const VehicleState& s, const SampleBounds& b) {
  Faults f;
  f.If(!Finite(s.stamp) || !Finite(s.p_W) || !Finite(s.v_W) || !Finite(s.R_WB) || !Finite(s.w_B) || !Finite(s.yaw),
       SampleFault::kNonFinite)
      .If(!TimeOk(s.stamp, b) || !InArena(s.p_W, b) || !SpeedOk(s.v_W, b), SampleFault::kOutOfBounds);
  return f.first;
}

std::optional<SampleFault> CheckCamera(const CameraIntrinsics& K, const Pose& X_WC, const SampleBounds& b) {
  Faults f;
  f.If(!Finite(K.fx) || !Finite(K.fy) || !Finite(K.cx) || !Finite(K.cy) || !Finite(X_WC.p) || !Finite(X_WC.R),
       SampleFault::kNonFinite)
      .If(K.width <= 0 || K.height <= 0 || K.width > b.max_image_side_px || K.height > b.max_image_side_px ||
              !(K.fx > 0) || !(K.fy > 0) || !InArena(X_WC.p, b),
          SampleFault::kOutOfBounds);
  return f.first;
}

std::optional<SampleFault> CheckDetections(const Detections& d, const SampleBounds& b) {
  Faults f;
  f.If(!Finite(d.t_capture), SampleFault::kNonFinite).If(!TimeOk(d.t_capture, b), SampleFault::kOutOfBounds);
  if (const auto c = CheckCamera(d.K, d.X_WC, b)) f.If(true, *c);
  for (const Detection& x : d.items)
    f.If(!Finite(x.center_px) || !Finite(x.box_px) || !Finite(x.radius_px) || !Finite(x.range) || !Finite(x.los_C) ||
             !Finite(x.confidence),
         SampleFault::kNonFinite)
        .If(x.range > b.max_abs_coordinate_m, SampleFault::kOutOfBounds);
  return f.first;
}

std::optional<SampleFault> CheckImageSize(std::int64_t width, std::int64_t height, std::uint64_t bytes,
                                          const SampleBounds& b) {
  if (width <= 0 || height <= 0 || width > b.max_image_side_px || height > b.max_image_side_px)
    return SampleFault::kImageSize;
  if (static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) * 3 != bytes)
    return SampleFault::kImageSize;
  return std::nullopt;
}

std::optional<SampleFault> CheckMessage(const Message& m, const SampleBounds& b) {
  return std::visit([&](const auto& x) { return Check(x, b); }, m);
}

bool SampleGate::Admit(const std::string& sender, std::optional<SampleFault> fault) {
  if (!fault && !Known(sender)) fault = SampleFault::kUnknownSender;
  if (!fault) return true;
  Refuse(sender, *fault);
  return false;
}

long SampleGate::refused_total() const {
  long n = 0;
  for (const auto& [sender, faults] : refused_)
    for (const auto& [fault, count] : faults) n += count;
  return n;
}

}  // namespace interceptor
