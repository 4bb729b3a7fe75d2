#include "app/lockstep.h"

#include <chrono>

#include <opencv2/imgproc.hpp>

#include "app/mission_record.h"
#include "core/error.h"
#include "guidance/geofence.h"

namespace interceptor {

SimLockstep::SimLockstep(const Scenario& s, PerceptionMode mode, const std::string& who)
    : world_(s),
      mode_(mode),
      oracle_({}, s.seed),
      renderer_(MakeRendererIf(mode == PerceptionMode::kCamera, world_, who)) {}

double SimLockstep::Advance() {
  world_.Advance(kControlDt);
  clock_.Reset(SecondsToMicros(world_.time()));
  return world_.time();
}

void SimLockstep::Sense(const std::string& uav, TaskKind task, const std::function<void(const CameraSample&)>& visit) {
  const Scenario& s = world_.scenario();
  auto& last = last_frame_us_.try_emplace(uav, std::array<std::int64_t, 3>{-1, -1, -1}).first->second;
  for (sim::CameraKind k : sim::kCameraKinds) {
    const CameraSchedule cs =
        mode_ == PerceptionMode::kCamera ? CameraFor(task, k, s) : CameraSchedule{sim::CameraConfigOf(s, k).rate, 1};
    if (cs.rate <= 0 || !clock_.Due(1.0 / cs.rate, last[static_cast<size_t>(k)])) continue;
    CameraSample sample;
    sample.camera = k;
    if (mode_ == PerceptionMode::kOracle)
      sample.oracle = oracle_.Observe(world_, uav, k);
    else
      Render(uav, k, cs.binning, sample);
    visit(sample);
  }
}

void SimLockstep::Render(const std::string& uav, sim::CameraKind k, int binning, CameraSample& sample) {
  const auto t0 = std::chrono::steady_clock::now();
  renderer_->Render(uav, k, frame_, binning);
  const cv::Mat rgb(frame_.image.height, frame_.image.width, CV_8UC3, frame_.image.rgb.data());
  cv::cvtColor(rgb, bgr_, cv::COLOR_RGB2BGR);
  render_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++frames_;
  sample.bgr = &bgr_;
  sample.info = {uav, sim::ToString(k), frame_.t_capture, frame_.K, frame_.X_WC};
}

Percepts PerceptSet::View() const {
  const auto at = [&](sim::CameraKind k) {
    const std::optional<Detections>& d = by_camera_[static_cast<size_t>(k)];
    return d ? &*d : nullptr;
  };
  return {at(sim::CameraKind::kHand), at(sim::CameraKind::kGimbal), at(sim::CameraKind::kDown)};
}

std::unique_ptr<Agent> MakeAgent(const Scenario& s, const std::string& uav, GrabStrategy strategy,
                                 bool adaptive_control) {
  std::map<UavRole, int> per_role;
  for (const UavConfig& u : s.uavs) {
    const int index = per_role[u.role]++;
    if (u.id != uav) continue;
    MissionConfig cfg = MakeMissionConfig(s, u, index, strategy);
    cfg.adaptive_control = adaptive_control;
    Geofence fence = Geofence::ForArena(s.arena.size, s.arena.X_WA());
    INTERCEPTOR_CHECK(fence.ok(), "the arena hull failed");
    return std::make_unique<Agent>(cfg, std::move(fence));
  }
  throw InputError("agent: --uav " + uav + " is not in the scenario");
}

}  // namespace interceptor
