// The lockstep both ways of flying a mission share: the in-process runner (`interceptor run`,
// app/runner) and the distributed simulator with its agent processes (`interceptor sim --serve`,
// `interceptor agent`, app/distributed).
//
//   simulator side  SimLockstep::Advance (one control period of physics), then per vehicle
//                   SimLockstep::Sense: each camera due under the vehicle's task, as the
//                   oracle's detections or as a rendered frame
//   agent side      the frames through the vehicle's CameraRig, everything into a PerceptSet,
//                   whose View() is the agent's Percepts for Agent::Step
//
// The runner hands the samples straight to the rig; the distributed simulator puts them on the
// wire and the agent process perceives them. Sense visits the vehicles' cameras in the same order
// either way, so the oracle draws its noise in the same order and both give the same mission
// (tests/app/lockstep_test.cc).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "app/camera_rig.h"
#include "app/perception_mode.h"
#include "core/clock.h"
#include "core/scenario.h"
#include "mission/agent.h"
#include "mission/mission_config.h"
#include "perception/pipeline.h"
#include "sim/oracle.h"
#include "sim/renderer.h"
#include "sim/world.h"

namespace interceptor {

// One camera due this tick: the oracle's detections, or a rendered frame with what the pipeline
// needs to know of it (the frame is valid until the next Sense).
struct CameraSample {
  sim::CameraKind camera = sim::CameraKind::kHand;
  Detections oracle;             // kOracle
  const cv::Mat* bgr = nullptr;  // kCamera: 8-bit BGR
  perception::FrameInfo info;    // kCamera
};

class SimLockstep {
 public:
  // `who` names the command in the error when camera mode finds no headless OpenGL.
  SimLockstep(const Scenario& s, PerceptionMode mode, const std::string& who);

  // One control period (kControlDt) of physics; returns the simulated time now.
  double Advance();
  // Visits each camera of `uav` due now while it flies `task` (hand, gimbal, down in turn): in
  // camera mode at CameraFor's rates and binning, in oracle mode at the scenario's camera rates.
  void Sense(const std::string& uav, TaskKind task, const std::function<void(const CameraSample&)>& visit);

  sim::World& world() { return world_; }
  const sim::World& world() const { return world_; }
  PerceptionMode mode() const { return mode_; }
  long frames() const { return frames_; }
  double render_s() const { return render_s_; }  // wall time rendering and converting frames

 private:
  void Render(const std::string& uav, sim::CameraKind k, int binning, CameraSample& sample);

  sim::World world_;
  PerceptionMode mode_;
  sim::OraclePerception oracle_;
  std::unique_ptr<sim::Renderer> renderer_;
  SimClock clock_;
  std::map<std::string, std::array<std::int64_t, 3>> last_frame_us_;  // per vehicle, per camera
  sim::RenderedFrame frame_;
  cv::Mat bgr_;
  long frames_ = 0;
  double render_s_ = 0;
};

// A vehicle's percepts of one tick, held by camera; View() points into it.
class PerceptSet {
 public:
  void Put(sim::CameraKind k, Detections d) { by_camera_[static_cast<size_t>(k)] = std::move(d); }
  Percepts View() const;

 private:
  std::array<std::optional<Detections>, 3> by_camera_;
};

// The agent of scenario vehicle `uav` (its role's index counted in the scenario's order, the
// arena's geo-fence); throws InputError when the scenario has no such vehicle.
std::unique_ptr<Agent> MakeAgent(const Scenario& s, const std::string& uav, GrabStrategy strategy,
                                 bool adaptive_control);

}  // namespace interceptor
