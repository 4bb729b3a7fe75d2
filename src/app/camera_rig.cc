#include "app/camera_rig.h"

namespace interceptor {

namespace {
constexpr double kSurveyRate = 10;  // [Hz] the hand camera's rate outside an engagement
constexpr int kBalloonBinning = 2;  // balloons (0.6 m across) need no full resolution
}  // namespace

// The cameras a task looks through, and how often (camera mode renders nothing else): the hand
// camera at its full rate while tracking, grabbing and popping (the servo steers by it, and a pop
// counts for the team once its balloon has been seen as often as the oracle sees it), at the
// survey rate while exploring and in standby; the downward camera to land. Looking for and
// popping balloons, the hand camera reads out binned 2 x 2: a balloon 30 m off is still 9 px
// across, and the frame costs half as much to render (three vehicles surveying at 10 Hz took most
// of a camera mission's time). The oracle reports every camera.
CameraSchedule CameraFor(TaskKind task, sim::CameraKind k, const Scenario& s) {
  switch (k) {
    case sim::CameraKind::kHand:
      if (task == TaskKind::kTrack || task == TaskKind::kGrab) return {s.cameras.hand.rate, 1};
      if (task == TaskKind::kExploreGrab || task == TaskKind::kGrabStandby)
        return {std::min(kSurveyRate, s.cameras.hand.rate), 1};
      if (task == TaskKind::kPop) return {s.cameras.hand.rate, kBalloonBinning};
      if (task == TaskKind::kExplorePop) return {std::min(kSurveyRate, s.cameras.hand.rate), kBalloonBinning};
      return {};
    case sim::CameraKind::kDown: return {task == TaskKind::kLand ? s.cameras.down.rate : 0, 1};
    case sim::CameraKind::kGimbal: return {};
  }
  return {};
}

namespace {
std::unique_ptr<perception::UavDetector> MakeUavDetector(const std::string& uav_model) {
  if (uav_model.empty()) return std::make_unique<perception::ClassicalUavDetector>();
  perception::DnnUavOptions d;
  d.model = uav_model;
  return std::make_unique<perception::DnnUavDetector>(d);
}
}  // namespace

CameraRig MakeRig(const UavConfig& u, const Scenario& s, const std::string& uav_model) {
  CameraRig rig;
  const perception::ColorModel& ball = perception::DefaultBallColorModel();
  const perception::ColorModel& balloon = perception::DefaultBalloonColorModel();
  perception::PipelineOptions hand;
  hand.ball = u.role == UavRole::kGrabber;  // the popper never needs the ball
  hand.ball_options.ball_diameter = s.target.ball.diameter;
  hand.ball_options.tether = s.target.ball.tether;
  hand.balloon_options.diameter = s.balloons.diameter;
  rig.pipelines[sim::CameraKind::kHand] =
      std::make_unique<perception::CameraPipeline>(hand, ball, balloon, MakeUavDetector(uav_model));
  perception::PipelineOptions down;
  down.uavs = down.ball = down.balloons = false;
  down.landing_pad = true;
  down.landing_pad_options.size_m = s.arena.takeoff_zone.size;
  rig.pipelines[sim::CameraKind::kDown] = std::make_unique<perception::CameraPipeline>(down, ball, balloon, nullptr);
  return rig;
}

std::optional<Detections> CameraRig::Perceive(sim::CameraKind k, const cv::Mat& bgr,
                                              const perception::FrameInfo& info) {
  const auto it = pipelines.find(k);
  if (it == pipelines.end()) return std::nullopt;
  return it->second->Process(bgr, info);
}

std::unique_ptr<sim::Renderer> MakeRendererIf(bool camera, sim::World& world, const std::string& who) {
  if (!camera) return nullptr;
  std::string error;
  auto renderer = sim::Renderer::Create(world, sim::GlBackend::kAuto, &error);
  if (!renderer) throw std::runtime_error(who + " --perception camera: no headless OpenGL: " + error);
  return renderer;
}

}  // namespace interceptor
