// run.mcap: the mission as the field's log tools open it (Foxglove, Lichtblick, PlotJuggler),
// written beside events.jsonl and telemetry.csv from the same record (app/mission_record.h), so
// that the lockstep runner and the distributed simulator write the same file. Messages are JSON
// with Foxglove's schemas (JSON Schema in the file): nlohmann-json writes them, Foxglove and
// Lichtblick read them without a message definition of ours, and zstd chunks take most of
// JSON's size back. Channels:
//   /tf               foxglove.FrameTransforms  W -> each vehicle, the target drone, the ball (10 Hz)
//   /scene            foxglove.SceneUpdate      the arena, its nets and the take-off zone (once);
//                                               the vehicles coloured by task, the target, tether
//                                               and ball, the standing balloons (10 Hz)
//   /<uav>/pose       foxglove.PoseInFrame      each vehicle's pose in W (10 Hz)
//   /<uav>/state      interceptor.UavState      position, velocity, yaw and task, for plots (10 Hz)
//   /events           foxglove.Log              every line of events.jsonl
//   /<uav>/<camera>/image        foxglove.CompressedImage   camera runs: a JPEG a second per camera
//   /<uav>/<camera>/annotations  foxglove.ImageAnnotations  that frame's detections (ball circles,
//                                                           UAV and balloon boxes, labels); none
//                                                           in the distributed simulator's file,
//                                                           whose agents detect in their own processes
// and the camera's pose at that frame on /tf (W -> <uav>/<camera>).
// tests/record/mcap_oracle_test.sh reads a mission's file with @mcap/core and validates every
// message against @foxglove/schemas.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "app/replay.h"
#include "core/detections.h"
#include "core/scenario.h"
#include "msgs/vocabulary.h"
#include "record/foxglove.h"
#include "record/mcap_writer.h"
#include "sim/world.h"

namespace interceptor {

class McapRecord {
 public:
  // Opens PATH (IoError when it cannot be written).
  McapRecord(const Scenario& s, const std::string& path);
  // The vehicles and targets at the world's time; `tasks` by vehicle id.
  void OnStep(const sim::World& world, const std::map<std::string, TaskKind>& tasks);
  // Whether a frame of this camera is to be recorded at t (kFrameEvery apart).
  bool FrameDue(const std::string& uav, const std::string& camera, double t) const;
  // A rendered frame (8-bit BGR) and the detections of it.
  void OnCameraFrame(const Detections& d, const cv::Mat& bgr);
  // One event of events.jsonl ({"t", "kind", "uav", ...}).
  void OnEvent(const nlohmann::json& event);
  void Close() { writer_.Close(); }
  // The recorded frames, for the report's replay (its camera view).
  const std::vector<CameraStill>& stills() const { return stills_; }

 private:
  void StaticScene();
  void Transforms(const sim::GroundTruth& gt, double t);
  void Vehicles(const sim::World& world, const std::map<std::string, TaskKind>& tasks, double t);
  void Targets(const sim::GroundTruth& gt, double t);
  // Writes the message `write` makes (on the writer it is given) on the channel.
  template <typename F>
  void Put(std::uint16_t channel, double t, F write) {
    write(message_.Begin());
    writer_.Write(channel, Nanoseconds(t), message_.text());
  }
  static std::uint64_t Nanoseconds(double t_s);
  void KeepStill(const Detections& d, const cv::Mat& bgr);

  const Scenario& s_;
  mcap::Writer writer_;
  foxglove::Message message_;
  std::uint16_t tf_ = 0, scene_ = 0, events_ = 0;
  std::map<std::string, std::uint16_t> pose_, state_;
  struct CameraChannels {
    std::uint16_t image = 0, annotations = 0;
    double last_t = -1e9;
  };
  std::map<std::string, CameraChannels> cameras_;  // by "<uav>/<camera>"
  std::vector<CameraStill> stills_;
  std::uint16_t image_schema_ = 0, annotations_schema_ = 0;
  std::vector<bool> balloon_shown_;
  bool static_written_ = false;
};

}  // namespace interceptor
