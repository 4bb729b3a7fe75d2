// libFuzzer target for the samples a process takes off the network: each DDS sample type the
// fleet reads, its fields from the fuzzer's bytes, through its conversion (comms/dds_convert.h)
// and the checks (comms/sample_check.h); an admitted set-point then through the autopilot
// emulation. What is admitted has its enumerators in range and its numbers finite, and the
// autopilot's force and torque stay finite whatever it is fed; nothing may crash.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "comms/dds_convert.h"
#include "sim/autopilot.h"

namespace {

using namespace interceptor;

void Require(bool ok) {
  if (!ok) __builtin_trap();
}

interceptor_msgs_msg_dds__Vector3_ Vector(FuzzedDataProvider& in) {
  return {in.ConsumeFloatingPoint<double>(), in.ConsumeFloatingPoint<double>(), in.ConsumeFloatingPoint<double>()};
}

void Setpoint(FuzzedDataProvider& in, std::string& uav) {
  interceptor_msgs_msg_dds__Setpoint_ s{};
  uav = in.ConsumeRandomLengthString(8);
  s.uav = uav.data();
  s.step = in.ConsumeIntegral<std::uint64_t>();
  s.stamp = in.ConsumeFloatingPoint<double>();
  s.mode = in.ConsumeIntegral<std::uint8_t>();
  s.v_w = Vector(in);
  s.yaw_rate = in.ConsumeFloatingPoint<double>();
  s.takeoff_altitude = in.ConsumeFloatingPoint<double>();
  s.extend_arm = in.ConsumeBool();
  s.task = in.ConsumeIntegral<std::uint8_t>();
  const dds::Checked<SetpointMsg> c = dds::FromDds(s);
  const VehicleCommand& cmd = c.value.cmd;
  if (!c.fault) Require(AllFinite(cmd) && std::strcmp(ToString(c.value.task), "?") != 0);
  // The autopilot takes whatever it is given, checked or not.
  sim::AutopilotEmulator ap(VehicleConfig{}, Mat3::Identity());
  if (in.ConsumeBool()) ap.ArmInAir(0);
  VehicleState state;
  state.p_W = Vec3(0, 0, 5);
  const sim::AutopilotOutput out = ap.Update(state, cmd, 0.1, false, 0.004);
  Require(out.force_W.allFinite() && out.torque_W.allFinite());
}

void Assignment(FuzzedDataProvider& in, std::string& uav, std::string& reason) {
  interceptor_msgs_msg_dds__TaskAssignment_ s{};
  uav = in.ConsumeRandomLengthString(8);
  reason = in.ConsumeRandomLengthString(16);
  s.uav = uav.data();
  s.reason = reason.data();
  s.seq = in.ConsumeIntegral<std::int32_t>();
  s.task = in.ConsumeIntegral<std::uint8_t>();
  s.point_w = Vector(in);
  s.stamp = in.ConsumeFloatingPoint<double>();
  const auto c = dds::FromDds(s);
  if (!c.fault && !CheckMessage(c.value)) Require(std::strcmp(ToString(c.value.task), "?") != 0);
}

void Status(FuzzedDataProvider& in, std::string& uav, std::string& event, std::string& detail) {
  interceptor_msgs_msg_dds__TaskStatus_ s{};
  uav = in.ConsumeRandomLengthString(8);
  event = in.ConsumeBool() ? std::string(ToString(static_cast<MissionEvent>(
                                 in.ConsumeIntegralInRange<int>(0, static_cast<int>(kLastMissionEvent)))))
                           : in.ConsumeRandomLengthString(24);
  detail = in.ConsumeRandomLengthString(16);
  s.uav = uav.data();
  s.event = event.data();
  s.detail = detail.data();
  s.task = in.ConsumeIntegral<std::uint8_t>();
  s.assignment_seq = in.ConsumeIntegral<std::int32_t>();
  s.count = in.ConsumeIntegral<std::int32_t>();
  s.stamp = in.ConsumeFloatingPoint<double>();
  s.point_w = Vector(in);
  const auto c = dds::FromDds(s);
  if (!c.fault && !CheckMessage(c.value))
    Require(std::strcmp(ToString(c.value.task), "?") != 0 && std::strcmp(ToString(c.value.event), "?") != 0);
}

void Estimate(FuzzedDataProvider& in, std::string& sender) {
  interceptor_msgs_msg_dds__TargetEstimate_ s{};
  sender = in.ConsumeRandomLengthString(8);
  s.sender = sender.data();
  s.stamp = in.ConsumeFloatingPoint<double>();
  s.p_w = Vector(in);
  s.v_w = Vector(in);
  s.path_valid = in.ConsumeBool();
  s.shape = in.ConsumeIntegral<std::int32_t>();
  s.center_w = Vector(in);
  s.length = in.ConsumeFloatingPoint<double>();
  s.width = in.ConsumeFloatingPoint<double>();
  s.path_s = in.ConsumeFloatingPoint<double>();
  const TargetEstimateMsg m = dds::FromDds(s);
  if (!CheckMessage(m) && m.path_valid) Require(m.center_W.allFinite() && m.length > 0 && m.width > 0);
}

void Percepts(FuzzedDataProvider& in, std::string& camera) {
  std::vector<dds::DetectionT> items(in.ConsumeIntegralInRange<std::size_t>(0, 8));
  for (dds::DetectionT& x : items) {
    x.cls = in.ConsumeIntegral<std::uint8_t>();
    x.phase = in.ConsumeIntegral<std::uint8_t>();
    x.cx = in.ConsumeFloatingPoint<double>();
    x.range = in.ConsumeFloatingPoint<double>();
    x.los_c = Vector(in);
    x.confidence = in.ConsumeFloatingPoint<double>();
  }
  dds::DetectionsT s{};
  camera = in.ConsumeRandomLengthString(8);
  s.camera = camera.data();
  s.t_capture = in.ConsumeFloatingPoint<double>();
  s.fx = in.ConsumeFloatingPoint<double>();
  s.fy = in.ConsumeFloatingPoint<double>();
  s.width = in.ConsumeIntegral<std::int32_t>();
  s.height = in.ConsumeIntegral<std::int32_t>();
  s.r_wc[0] = s.r_wc[4] = s.r_wc[8] = 1;
  s.items._buffer = items.data();
  s.items._length = s.items._maximum = static_cast<std::uint32_t>(items.size());
  const dds::Checked<Detections> c = dds::FromDds(s, "uav1");
  if (c.fault) return;
  for (const Detection& d : c.value.items)
    Require(static_cast<int>(d.cls) <= static_cast<int>(DetectionClass::kLandingPad) && d.los_C.allFinite());
}

void Image(FuzzedDataProvider& in) {
  const std::int64_t w = in.ConsumeIntegral<std::int32_t>(), h = in.ConsumeIntegral<std::int32_t>();
  const std::uint64_t bytes = in.ConsumeIntegralInRange<std::uint64_t>(0, 1u << 20);
  if (!CheckImageSize(w, h, bytes)) Require(static_cast<std::uint64_t>(w * h * 3) == bytes);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  std::string a, b, c;
  switch (in.ConsumeIntegralInRange<int>(0, 5)) {
    case 0: Setpoint(in, a); break;
    case 1: Assignment(in, a, b); break;
    case 2: Status(in, a, b, c); break;
    case 3: Estimate(in, a); break;
    case 4: Percepts(in, a); break;
    default: Image(in); break;
  }
  return 0;
}
