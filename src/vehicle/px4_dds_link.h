// A vehicle's link over PX4's DDS topics (px4_dds.h), under the MAVLink state machines: the
// companion (MavlinkVehicle) and the emulated autopilot (EmulatedAutopilot) hand it the MAVLink
// frames they would send, it writes them as the px4_msgs samples PX4 exchanges for them, and
// what it reads comes back as the MAVLink frames PX4's mavlink module would have made of it.
// The wire is PX4's: topics rt/[NS/]fmu/in|out/..., px4_msgs types, PX4's QoS, PX4's
// microsecond timestamps; no MAVLink byte travels.
//
// What each side writes (what the other does not read, nothing travels for):
//   companion  SET_POSITION_TARGET_LOCAL_NED -> offboard_control_mode + trajectory_setpoint,
//              COMMAND_LONG -> vehicle_command; its HEARTBEAT has no DDS twin (the
//              offboard_control_mode stream is PX4's proof of a live companion)
//   autopilot  HEARTBEAT -> vehicle_status, the latest LOCAL_POSITION_NED and
//              ATTITUDE_QUATERNION -> one vehicle_odometry per Send that has either (PX4's
//              odometry carries both, of one instant), EXTENDED_SYS_STATE ->
//              vehicle_land_detected, COMMAND_ACK -> vehicle_command_ack; SYS_STATUS and
//              STATUSTEXT are not among the bridged topics
// The byte counts are those of the frames the reader makes of each sample (the writer encodes the
// same message): both ends of a lockstep agree on them as they do over UDP (ByteLink::ReceiveUntil).
// tests/vehicle/px4_dds_link_test.cc.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <dds/dds.h>

#include "vehicle/byte_link.h"
#include "vehicle/mavlink_frame.h"
#include "vehicle/mavlink_messages.h"
#include "vehicle/px4_dds.h"

namespace interceptor::vehicle {

enum class Px4DdsSide { kCompanion, kAutopilot };

class Px4DdsLink final : public ByteLink {
 public:
  // On `participant`'s domain, under namespace `ns` (empty: none); `sysid`: the vehicle's system
  // id (the autopilot's frames are (sysid, 1), the companion's (sysid, 191)).
  Px4DdsLink(dds_entity_t participant, const std::string& ns, Px4DdsSide side, std::uint8_t sysid);
  ~Px4DdsLink() override;
  Px4DdsLink(const Px4DdsLink&) = delete;
  Px4DdsLink& operator=(const Px4DdsLink&) = delete;

  void Send(std::span<const std::uint8_t> bytes) override;
  std::size_t Receive(std::vector<std::uint8_t>& out, double timeout_s) override;
  std::string Describe() const override;

 private:
  void SendFromCompanion(const mavlink::Frame& f);
  // True for a position or an attitude: they go out together, as one odometry per Send.
  bool SendFromAutopilot(const mavlink::Frame& f);
  std::size_t TakeAsCompanion(std::vector<std::uint8_t>& out);
  std::size_t TakeAsAutopilot(std::vector<std::uint8_t>& out);
  void Write(px4::Topic topic, const void* sample);
  // The frame the reader makes of `msg`, appended to `out` (reading) or only counted (writing).
  template <class M>
  void Frame(const M& msg, std::vector<std::uint8_t>* out);

  std::string ns_;
  Px4DdsSide side_;
  std::uint8_t sysid_;
  mavlink::Parser parser_;
  mavlink::Encoder encoder_;  // the frames this side reads: the other side's ids
  std::uint64_t now_us_ = 0;  // PX4's clock as the last frame gave it
  std::optional<mavlink::LocalPositionNed> position_;
  std::optional<mavlink::AttitudeQuaternion> attitude_;
  std::vector<dds_entity_t> topics_, writers_, readers_;  // by px4::Topic, 0 where this side has none
  dds_entity_t waitset_ = 0;
};

}  // namespace interceptor::vehicle
