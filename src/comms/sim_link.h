// The simulator's link to the other processes in distributed mode (over Cyclone DDS). The
// simulator owns the clock and keeps everyone in lockstep: each control step it publishes the
// time, each UAV's state with that step's oracle percepts (or the step's rendered frames, camera
// mode), and waits until every live agent has answered with its setpoint for the step. An agent
// whose setpoint writer loses its liveliness (lease 0.5 s: the process died) is no longer waited for.
//
//   rt/interceptor/sim/clock     SimClock_     reliable, keep last   the simulator -> master, agents
//   rt/<uav>/sim/feed            VehicleFeed_  reliable, keep last   the simulator -> that agent
//   rt/<uav>/sim/image           Image_        reliable, keep last   the simulator -> that agent
//   rt/interceptor/sim/setpoint  Setpoint_     reliable, keep all, liveliness 0.5 s   agents -> the simulator
//
// And an operator's orders to the master (OperatorLink):
//   rt/interceptor/operator/order  OperatorOrder_  reliable, volatile, keep last 8  `master --land-all` -> master
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "comms/dds_domain.h"
#include "comms/sample_check.h"
#include "msgs/messages.h"
#include "core/detections.h"
#include "core/vehicle.h"

namespace interceptor {

struct SimClockMsg {
  std::uint64_t step = 0;
  double t = 0;       // [s] simulated
  bool done = false;  // the mission is over: everyone stops
};

struct VehicleFeedMsg {
  std::string uav;
  std::uint64_t step = 0;
  double t = 0;
  VehicleState state;
  std::vector<Detections> percepts;  // oracle: this step's new detections, per camera
  int images = 0;                    // camera mode: frames for this step published on the image topic
  // Over MAVLink (sim --serve --vehicles mavlink-*): the bytes this UAV's autopilot has sent the
  // agent's --vehicle port in all, this step's included; the agent reads its link until they are
  // there, so the lockstep holds across the two channels. 0: the simulator serves no MAVLink.
  std::uint64_t vehicle_bytes = 0;
};

struct ImageMsg {
  std::string uav, camera;
  std::uint64_t step = 0;
  double t_capture = 0;
  CameraIntrinsics K;
  Pose X_WC;
  std::vector<std::uint8_t> bgr;  // K.height rows of K.width BGR pixels, top row first
};

struct SetpointMsg {
  std::string uav;
  std::uint64_t step = 0;  // 0: hello, before the first step
  VehicleCommand cmd;
  TaskKind task = TaskKind::kIdle;  // what the agent runs (which cameras the simulator renders)
  std::uint64_t vehicle_bytes = 0;  // over MAVLink: the bytes the agent has sent its vehicle in all
};

// The simulator's end.
class SimServerLink {
 public:
  SimServerLink(std::shared_ptr<DdsDomain> domain, const std::vector<std::string>& uavs);
  ~SimServerLink();
  void PublishClock(const SimClockMsg& c);
  void PublishFeed(const VehicleFeedMsg& f);
  void PublishImage(const ImageMsg& im);
  // Waits up to timeout_s for setpoints (returns as soon as some are there).
  std::vector<SetpointMsg> TakeSetpoints(double timeout_s);
  // Agents whose setpoint writers are alive, and those lost since the last call.
  std::set<std::string> AliveAgents() const;
  std::vector<std::string> TakeLostAgents();
  // The setpoints TakeSetpoints refused (sample_check.h): a vehicle not of the fleet, a bad
  // enumerator, a non-finite number. A speed beyond the bounds is clamped, not refused.
  const SampleGate& samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// An agent's end.
class AgentLink {
 public:
  AgentLink(std::shared_ptr<DdsDomain> domain, const std::string& uav);
  ~AgentLink();
  // The next feed for this UAV, waiting up to timeout_s.
  std::optional<VehicleFeedMsg> WaitFeed(double timeout_s);
  // Frames received for a step (camera mode), waiting up to timeout_s for `count` of them.
  std::vector<ImageMsg> TakeImages(std::uint64_t step, int count, double timeout_s);
  void PublishSetpoint(const SetpointMsg& s);
  std::optional<SimClockMsg> LatestClock();
  // The feeds and images refused: another vehicle's, non-finite, an image whose size is not its data's.
  const SampleGate& samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The clock alone (the master).
class ClockLink {
 public:
  explicit ClockLink(std::shared_ptr<DdsDomain> domain);
  ~ClockLink();
  // The newest clock, waiting up to timeout_s for one newer than the last returned.
  std::optional<SimClockMsg> WaitClock(double timeout_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// An operator's orders to the running master (`interceptor master --land-all`).
enum class OperatorOrder : std::uint8_t { kLandAll = 1 };

class OperatorLink {
 public:
  enum class End { kOperator, kMaster };
  // The operator's end writes (as `sender`), the master's reads, from construction on.
  OperatorLink(std::shared_ptr<DdsDomain> domain, End end, const std::string& sender = "");
  ~OperatorLink();
  // The operator's end: waits up to wait_s for a master to hear (its reader matched), sends the
  // order and waits for the master's acknowledgement. False when no master heard it in time.
  bool Send(OperatorOrder order, double wait_s);
  // The master's end: the orders received since the last call, with who sent each.
  std::vector<std::pair<OperatorOrder, std::string>> Take();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace interceptor
