// Distributed mode: the simulator, the master and each agent as separate processes over
// Cyclone DDS (docs/architecture.md: `interceptor sim --serve`, `interceptor master`,
// `interceptor agent --uav ID`). The simulator owns the clock and steps everyone in lockstep
// (or paces itself to the wall clock with --realtime, or to a multiple of it with --speed); the
// master steps on the simulator's clock every 0.2 s; an agent steps on each feed of its UAV and
// answers with its setpoint.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/perception_mode.h"
#include "app/vehicle_link.h"
#include "core/scenario.h"
#include "mission/mission_config.h"

namespace interceptor {

struct DdsOptions {
  int domain = -1;     // -1: the configuration's (0 without one)
  std::string config;  // a Cyclone DDS XML file (sets CYCLONEDDS_URI); empty: the environment's
  std::string secure;  // scripts/fleet-pki.sh's folder: DDS Security with this node's identity; empty: none
  // The simulator's and the agents' lockstep link (clock, feeds, images, set-points: what stands
  // for each vehicle's own wiring) on a domain of its own, which a configuration may put on
  // another network than the fleet's (-1: the fleet's domain). The master needs only the fleet's.
  int link_domain = -1;
};

class DdsDomain;
// This process on the domain `o` names, as `node` (o.config, when set, is the Cyclone XML; with
// o.secure, the node's DDS Security fragment, o.secure/<node>/security.xml, is added to it).
std::shared_ptr<DdsDomain> JoinDomain(const DdsOptions& o, const std::string& node);
// The lockstep link's domain: o's link_domain when set (the same node, the same configuration),
// else `fleet` itself.
std::shared_ptr<DdsDomain> JoinLinkDomain(const DdsOptions& o, const std::string& node,
                                          const std::shared_ptr<DdsDomain>& fleet);

// How camera mode's frames reach the agents: with their pixels on the image topic (kDds), or as
// real cameras' do, each camera a stream the agent opens with OpenCV's VideoCapture (kGstreamer:
// sim/camera_stream.h; the image topic then announces each frame, its pose and capture time,
// without its pixels).
enum class CameraTransport { kDds, kGstreamer };
CameraTransport ParseCameraTransport(const std::string& text, const std::string& who);

struct ServeOptions {
  DdsOptions dds;
  std::string out_dir;
  PerceptionMode perception = PerceptionMode::kOracle;  // oracle: the simulator sends detections; camera: frames
  double speed = 0;  // simulated seconds per wall second at most; 0: as fast as the lockstep goes
  bool progress = false;
  double wait_s = 60;          // [s] wall: how long to wait for the agents to appear
  double step_timeout_s = 10;  // [s] wall: a live agent that has not answered by then is lost
  // native: the feed carries the state and the set-point the command. mavlink-px4/-ardupilot: an
  // emulated autopilot per vehicle, on the simulated clock, over UDP on 127.0.0.1: vehicle i of
  // the scenario (from 0) sends from mavlink_port + 40 + i to mavlink_port + i, where its agent
  // listens (--vehicle mavlink:udpin://127.0.0.1:14540 for the first), as PX4 SITL's instances do.
  VehicleLinkKind vehicles = VehicleLinkKind::kNative;
  int mavlink_port = 14540;
  std::string vehicle_keys;  // a folder with <uav>.key MAVLink signing keys (empty: unsigned)
  // kGstreamer: vehicle i's camera k streams on 127.0.0.1 at camera_port + 3 i + k (hand 0,
  // gimbal 1, down 2).
  CameraTransport cameras = CameraTransport::kDds;
  int camera_port = 5600;
  // Each vehicle's arm and basket behind an emulated controller on a pseudo-terminal
  // (devices/manipulator_controller.h), for the agent's --manipulator serial:DEVICE:BAUD; the arm
  // then follows the controller, not the set-point.
  bool manipulator_ptys = false;
  // With either: out_dir/devices/<uav>.args, one argument a line, gives each agent's --camera,
  // --calibration and --manipulator.
};

struct AgentProcessOptions {
  DdsOptions dds;
  std::string uav;
  PerceptionMode perception = PerceptionMode::kOracle;
  std::string uav_model;
  GrabStrategy strategy = GrabStrategy::kStandoff;
  bool adaptive_control = true;
  double sim_timeout_s = 30;    // [s] wall without a feed after the start: the simulator is gone
  std::string vehicle = "sim";  // where the vehicle is: a URL (vehicle/endpoint.h)
  std::string vehicle_key;      // a MAVLink signing key file (empty: unsigned)
  // The arm and gripper controller: sim (the simulator's arm and switches) or
  // serial:DEVICE:BAUD (devices/manipulator_link.h: the switches and the arm's state come from it).
  std::string manipulator = "sim";
  // camera mode: --camera hand=SOURCE[,gimbal=SOURCE][,down=SOURCE] (app/camera_sources.h): those
  // cameras' frames come through VideoCapture; --calibration: their calibration files.
  std::string cameras, calibrations;
};

struct MasterProcessOptions {
  DdsOptions dds;
  double sim_timeout_s = 30;  // [s] wall without a clock after the start: the simulator is gone
};

// Each returns when the simulator says the mission is over. ServeSim returns summary.json.
nlohmann::json ServeSim(const Scenario& s, const ServeOptions& o);
void RunAgentProcess(const Scenario& s, const AgentProcessOptions& o);
void RunMasterProcess(const Scenario& s, const MasterProcessOptions& o);
// `interceptor master --land-all`: the order to the master running on the domain; false when no
// master acknowledged it within wait_s.
bool SendLandAll(const MasterProcessOptions& o, double wait_s);

}  // namespace interceptor
