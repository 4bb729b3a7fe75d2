// Our message structs to and from the C types idlc generates from interceptor_msgs.idl.
// A converted sample points into the message it came from (strings) and into a Holder
// (sequences): both must outlive the dds_write. Internal to comms_dds.
#pragma once

#include <cmath>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "comms/sample_check.h"
#include "comms/sim_link.h"
#include "msgs/messages.h"
#include "core/detections.h"
#include "core/vehicle.h"
#include "interceptor_msgs.h"

namespace interceptor::dds {

using Vector3T = interceptor_msgs_msg_dds__Vector3_;
using DetectionT = interceptor_msgs_msg_dds__Detection_;
using DetectionsT = interceptor_msgs_msg_dds__Detections_;

// Storage for a sample's sequences while it is written.
struct Holder {
  std::deque<std::vector<DetectionT>> detections;
  std::vector<DetectionsT> percepts;
};

// The CDR (XCDR1) size of a sample, field by field, for the bandwidth figures.
class CdrCounter {
 public:
  CdrCounter& Bytes(int n) { return Add(1, n); }
  CdrCounter& Int32(int n) { return Add(4, 4 * n); }
  CdrCounter& Doubles(int n) { return Add(8, 8 * n); }
  CdrCounter& String(const std::string& s) {
    Add(4, 4);
    size_ += static_cast<long>(s.size()) + 1;
    return *this;
  }
  long size() const { return size_ + 4; }  // plus the encapsulation header

 private:
  CdrCounter& Add(int align, int n) {
    size_ = (size_ + align - 1) / align * align + n;
    return *this;
  }
  long size_ = 0;
};

inline char* Str(const std::string& s) { return const_cast<char*>(s.c_str()); }
// A message converted from its sample, with the first fault the conversion found (an enumerator
// out of range); the values' own checks (CheckMessage) come after.
template <typename T>
struct Checked {
  T value;
  std::optional<SampleFault> fault;
};

// The enumerator of a wire value, or `fallback` with the fault recorded.
template <typename E>
E EnumOrFault(std::int64_t v, E last, E fallback, std::optional<SampleFault>& fault) {
  const std::optional<E> e = EnumFromWire(v, last);
  if (!e && !fault) fault = SampleFault::kBadEnum;
  return e.value_or(fallback);
}

inline Vector3T ToDds(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 FromDds(const Vector3T& v) { return {v.x, v.y, v.z}; }
inline std::string FromDds(const char* s) { return s ? s : ""; }

inline interceptor_msgs_msg_dds__UavState_ ToDds(const UavStateMsg& m, Holder&) {
  return {Str(m.uav), m.stamp, ToDds(m.p_W), ToDds(m.v_W), m.yaw, m.priority, m.airborne};
}
inline UavStateMsg FromDds(const interceptor_msgs_msg_dds__UavState_& s) {
  UavStateMsg m;
  m.uav = FromDds(s.uav);
  m.stamp = s.stamp;
  m.p_W = FromDds(s.p_w);
  m.v_W = FromDds(s.v_w);
  m.yaw = s.yaw;
  m.priority = s.priority;
  m.airborne = s.airborne;
  return m;
}

inline interceptor_msgs_msg_dds__Heartbeat_ ToDds(const HeartbeatMsg& m, Holder&) {
  return {Str(m.sender), m.stamp, m.epoch};
}
inline HeartbeatMsg FromDds(const interceptor_msgs_msg_dds__Heartbeat_& s) {
  return {FromDds(s.sender), s.stamp, s.epoch};
}

// An absent point crosses the wire as NaN, the IDL having no optional members (rosidl's rule).
inline Vector3T ToDds(const std::optional<Vec3>& p) { return ToDds(p.value_or(Vec3::Constant(std::nan("")))); }
inline std::optional<Vec3> OptionalFromDds(const Vector3T& v) {
  const Vec3 p = FromDds(v);
  return p.allFinite() ? std::optional<Vec3>(p) : std::nullopt;
}

inline interceptor_msgs_msg_dds__TaskAssignment_ ToDds(const TaskAssignmentMsg& m, Holder&) {
  return {Str(m.uav), m.seq, static_cast<uint8_t>(m.task), ToDds(m.point_W), Str(m.reason), m.stamp, m.epoch};
}
inline Checked<TaskAssignmentMsg> FromDds(const interceptor_msgs_msg_dds__TaskAssignment_& s) {
  Checked<TaskAssignmentMsg> c;
  TaskAssignmentMsg& m = c.value;
  m.uav = FromDds(s.uav);
  m.seq = s.seq;
  m.task = EnumOrFault(s.task, kLastTaskKind, TaskKind::kIdle, c.fault);
  m.point_W = OptionalFromDds(s.point_w);
  m.reason = FromDds(s.reason);
  m.stamp = s.stamp;
  m.epoch = s.epoch;
  return c;
}

inline interceptor_msgs_msg_dds__TaskStatus_ ToDds(const TaskStatusMsg& m, Holder&) {
  return {Str(m.uav),       static_cast<uint8_t>(m.task),
          m.assignment_seq, const_cast<char*>(ToString(m.event)),
          m.count,          m.stamp,
          Str(m.detail),    ToDds(m.point_W),
          m.grabbed,        m.path_known,
          m.balloons_done,  m.ball_gone};
}
// A status whose event has no name in our vocabulary is no status of ours: a bad enumerator.
inline Checked<TaskStatusMsg> FromDds(const interceptor_msgs_msg_dds__TaskStatus_& s) {
  Checked<TaskStatusMsg> c;
  TaskStatusMsg& m = c.value;
  const std::optional<MissionEvent> event = ParseMissionEvent(FromDds(s.event));
  if (!event) c.fault = SampleFault::kBadEnum;
  m.uav = FromDds(s.uav);
  m.task = EnumOrFault(s.task, kLastTaskKind, TaskKind::kIdle, c.fault);
  m.assignment_seq = s.assignment_seq;
  m.event = event.value_or(MissionEvent::kTaskStarted);
  m.count = s.count;
  m.stamp = s.stamp;
  m.detail = FromDds(s.detail);
  m.point_W = OptionalFromDds(s.point_w);
  m.grabbed = s.grabbed;
  m.path_known = s.path_known;
  m.balloons_done = s.balloons_done;
  m.ball_gone = s.ball_gone;
  return c;
}

inline interceptor_msgs_msg_dds__TargetEstimate_ ToDds(const TargetEstimateMsg& m, Holder&) {
  return {Str(m.sender), m.stamp, ToDds(m.p_W), ToDds(m.v_W), m.path_valid, m.shape, ToDds(m.center_W),
          m.length,      m.width, m.yaw,        m.pitch,      m.roll,       m.path_s};
}
inline TargetEstimateMsg FromDds(const interceptor_msgs_msg_dds__TargetEstimate_& s) {
  TargetEstimateMsg m;
  m.sender = FromDds(s.sender);
  m.stamp = s.stamp;
  m.p_W = FromDds(s.p_w);
  m.v_W = FromDds(s.v_w);
  m.path_valid = s.path_valid;
  m.shape = s.shape;
  m.center_W = FromDds(s.center_w);
  m.length = s.length;
  m.width = s.width;
  m.yaw = s.yaw;
  m.pitch = s.pitch;
  m.roll = s.roll;
  m.path_s = s.path_s;
  return m;
}

inline void ToDds(const Mat3& R, double out[9]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = R(r, c);
}
inline Mat3 MatFromDds(const double in[9]) {
  Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = in[3 * r + c];
  return R;
}

// A camera's intrinsics and pose, in the fields the IDL types that carry one share
// (fx, fy, cx, cy, width, height, p_wc, r_wc).
template <typename T>
void CameraToDds(const CameraIntrinsics& K, const Pose& X_WC, T& s) {
  s.fx = K.fx;
  s.fy = K.fy;
  s.cx = K.cx;
  s.cy = K.cy;
  s.width = K.width;
  s.height = K.height;
  s.p_wc = ToDds(X_WC.p);
  ToDds(X_WC.R, s.r_wc);
}
template <typename T>
void CameraFromDds(const T& s, CameraIntrinsics& K, Pose& X_WC) {
  K.fx = s.fx;
  K.fy = s.fy;
  K.cx = s.cx;
  K.cy = s.cy;
  K.width = s.width;
  K.height = s.height;
  X_WC.p = FromDds(s.p_wc);
  X_WC.R = MatFromDds(s.r_wc);
}

inline DetectionsT ToDds(const Detections& d, Holder& h) {
  DetectionsT s{};
  s.camera = Str(d.camera);
  s.t_capture = d.t_capture;
  CameraToDds(d.K, d.X_WC, s);
  std::vector<DetectionT>& items = h.detections.emplace_back();
  for (const Detection& x : d.items)
    items.push_back({static_cast<uint8_t>(x.cls), x.track_id, x.center_px.x(), x.center_px.y(), x.box_px.x(),
                     x.box_px.y(), x.radius_px, x.range, ToDds(x.los_C), x.confidence, static_cast<uint8_t>(x.phase)});
  s.items._maximum = s.items._length = static_cast<uint32_t>(items.size());
  s.items._buffer = items.data();
  s.items._release = false;
  return s;
}
inline Checked<Detections> FromDds(const DetectionsT& s, const std::string& uav) {
  Checked<Detections> c;
  Detections& d = c.value;
  d.uav = uav;
  d.camera = FromDds(s.camera);
  d.t_capture = s.t_capture;
  CameraFromDds(s, d.K, d.X_WC);
  for (uint32_t i = 0; i < s.items._length; ++i) {
    const DetectionT& x = s.items._buffer[i];
    Detection o;
    o.cls = EnumOrFault(x.cls, DetectionClass::kLandingPad, DetectionClass::kUav, c.fault);
    o.track_id = x.track_id;
    o.center_px = {x.cx, x.cy};
    o.box_px = {x.bw, x.bh};
    o.radius_px = x.radius_px;
    o.range = x.range;
    o.los_C = FromDds(x.los_c);
    o.confidence = x.confidence;
    o.phase = EnumOrFault(x.phase, BallPhase::kGrab, BallPhase::kNone, c.fault);
    d.items.push_back(o);
  }
  if (!c.fault) c.fault = CheckDetections(d);
  return c;
}

// An agent's set-point for a step: its mode and task checked against their ranges, its numbers
// by CheckCommand (non-finite ones refuse it, a speed beyond the bounds is clamped).
inline Checked<SetpointMsg> FromDds(const interceptor_msgs_msg_dds__Setpoint_& s) {
  Checked<SetpointMsg> c;
  SetpointMsg& m = c.value;
  m.uav = FromDds(s.uav);
  m.step = s.step;
  m.cmd.stamp = s.stamp;
  m.cmd.mode = EnumOrFault(s.mode, FlightMode::kHold, FlightMode::kHold, c.fault);
  m.cmd.v_W = FromDds(s.v_w);
  m.cmd.yaw_rate = s.yaw_rate;
  m.cmd.takeoff_altitude = s.takeoff_altitude;
  m.cmd.extend_arm = s.extend_arm;
  m.task = EnumOrFault(s.task, kLastTaskKind, TaskKind::kIdle, c.fault);
  m.vehicle_bytes = s.vehicle_bytes;
  if (!c.fault) c.fault = CheckCommand(m.cmd);
  return c;
}

}  // namespace interceptor::dds
