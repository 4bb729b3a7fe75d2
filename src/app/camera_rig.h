// The cameras in the loop (camera mode), shared by the lockstep runner, the distributed
// simulator (which renders) and the agent process (which perceives): which cameras a task
// looks through and how often, and one UAV's perception pipelines.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "msgs/messages.h"
#include "core/scenario.h"
#include "perception/pipeline.h"
#include "sim/oracle.h"
#include "sim/renderer.h"
#include "sim/world.h"

namespace interceptor {

// How a task renders camera k: at what rate [Hz] (0: not at all) and binned by how much.
struct CameraSchedule {
  double rate = 0;
  int binning = 1;
};
CameraSchedule CameraFor(TaskKind task, sim::CameraKind k, const Scenario& s);

// One UAV's camera pipelines.
struct CameraRig {
  std::map<sim::CameraKind, std::unique_ptr<perception::CameraPipeline>> pipelines;
  // The detections in camera k's frame `bgr`; none when the rig has no pipeline for k.
  std::optional<Detections> Perceive(sim::CameraKind k, const cv::Mat& bgr, const perception::FrameInfo& info);
};
// uav_model: a YOLO model for the UAV detector (empty: the classical detector).
CameraRig MakeRig(const UavConfig& u, const Scenario& s, const std::string& uav_model);

// The headless renderer of the world when camera mode needs one (null otherwise); throws
// naming `who` when there is no OpenGL.
std::unique_ptr<sim::Renderer> MakeRendererIf(bool camera, sim::World& world, const std::string& who);

}  // namespace interceptor
