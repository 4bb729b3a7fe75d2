#include "app/mcap_record.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/base64.h"
#include "app/palette.h"

namespace interceptor {

namespace {
using foxglove::Entity;
using foxglove::Rgba;
using foxglove::Schema;

constexpr char kWorld[] = "W";
const Vec3 kVehicleBox(1.0, 1.0, 0.3);  // [m] the airframe's extent, for the 3D panel
const Vec3 kTargetBox(0.8, 0.8, 0.3);   // [m]
constexpr double kBallShown = 0.25;     // [m] the ball drawn larger than its 0.1 m, to be seen
constexpr double kNetThickness = 0.05;  // [m]
constexpr double kFrameEvery = 1.0;     // [s] simulated, between a camera's recorded frames
constexpr int kJpegQuality = 70;
constexpr int kStillWidth = 480;  // [px] the report's copies of the frames
constexpr int kStillQuality = 60;

Rgba Of(const Rgb& c, double a = 1.0) { return {c.r, c.g, c.b, a}; }

// The vehicle state's own schema (not one of Foxglove's): flat fields for plots.
std::string UavStateSchema() {
  const nlohmann::json vec = {
      {"type", "object"},
      {"properties", {{"x", {{"type", "number"}}}, {"y", {{"type", "number"}}}, {"z", {{"type", "number"}}}}},
      {"required", {"x", "y", "z"}}};
  const nlohmann::json time = {{"type", "object"},
                               {"properties", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}}},
                               {"required", {"sec", "nsec"}}};
  return nlohmann::json{{"title", "interceptor.UavState"},
                        {"type", "object"},
                        {"properties",
                         {{"timestamp", time},
                          {"task", {{"type", "string"}}},
                          {"airborne", {{"type", "boolean"}}},
                          {"p_W", vec},
                          {"v_W", vec},
                          {"yaw", {{"type", "number"}}}}},
                        {"required", {"timestamp", "task", "airborne", "p_W", "v_W", "yaw"}}}
      .dump();
}

// A message of UavStateSchema.
void UavState(foxglove::Json& w, double t, TaskKind task, const VehicleState& st) {
  w.StartObject();
  foxglove::Key(w, "timestamp"), foxglove::Time(w, t);
  foxglove::Key(w, "task"), foxglove::String(w, ToString(task));
  foxglove::Key(w, "airborne"), w.Bool(st.airborne);
  foxglove::Key(w, "p_W"), foxglove::Vector3(w, st.p_W);
  foxglove::Key(w, "v_W"), foxglove::Vector3(w, st.v_W);
  foxglove::Key(w, "yaw"), foxglove::Number(w, st.yaw);
  w.EndObject();
}

// Events that are safety's or a lost ball's are warnings; the rest are the mission's news.
foxglove::LogLevel LevelOf(const std::string& kind) {
  const EventMark m = EventMarkOf(kind);
  return m == EventMark::kFault || m == EventMark::kSafety ? foxglove::LogLevel::kWarning : foxglove::LogLevel::kInfo;
}
}  // namespace

std::uint64_t McapRecord::Nanoseconds(double t_s) {
  return static_cast<std::uint64_t>(std::llround(std::max(0.0, t_s) * 1e9));
}

McapRecord::McapRecord(const Scenario& s, const std::string& path) : s_(s) {
  writer_.Open(path);
  const auto schema = [&](Schema k) {
    return writer_.AddSchema(foxglove::Name(k), "jsonschema", foxglove::JsonSchema(k));
  };
  tf_ = writer_.AddChannel(schema(Schema::kFrameTransforms), "/tf", "json");
  scene_ = writer_.AddChannel(schema(Schema::kSceneUpdate), "/scene", "json");
  events_ = writer_.AddChannel(schema(Schema::kLog), "/events", "json");
  image_schema_ = schema(Schema::kCompressedImage);
  annotations_schema_ = schema(Schema::kImageAnnotations);
  const std::uint16_t pose = schema(Schema::kPoseInFrame);
  const std::uint16_t state = writer_.AddSchema("interceptor.UavState", "jsonschema", UavStateSchema());
  for (const UavConfig& u : s.uavs) {
    pose_[u.id] = writer_.AddChannel(pose, "/" + u.id + "/pose", "json");
    state_[u.id] = writer_.AddChannel(state, "/" + u.id + "/state", "json", {{"role", ToString(u.role)}});
  }
}

// The arena's outline and nets, and the take-off zone, in W.
void McapRecord::StaticScene() {
  const Pose X_WA = s_.arena.X_WA();
  const Quat q_WA(X_WA.R);
  const Vec3& size = s_.arena.size;
  Entity arena(0, kWorld, "arena");
  const double hx = size.x() / 2, hy = size.y() / 2;
  const std::vector<Vec3> corners_A = {{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}};
  std::vector<Vec3> floor, top;
  for (const Vec3& c : corners_A) floor.push_back(X_WA.apply(c)), top.push_back(X_WA.apply(c + Vec3(0, 0, size.z())));
  arena.Line(floor, 0.1, {0.2, 0.2, 0.2, 1}, true).Line(top, 0.05, {0.2, 0.2, 0.2, 0.6}, true);
  const Rgba net{0.3, 0.3, 0.3, 0.15};
  for (int side : {-1, 1}) {
    arena.Cube(X_WA.apply(Vec3(side * hx, 0, size.z() / 2)), Vec3(kNetThickness, size.y(), size.z()), net, q_WA);
    arena.Cube(X_WA.apply(Vec3(0, side * hy, size.z() / 2)), Vec3(size.x(), kNetThickness, size.z()), net, q_WA);
  }
  const TakeoffZone& z = s_.arena.takeoff_zone;
  Entity zone(0, kWorld, "takeoff_zone");
  zone.Cube(X_WA.apply(Vec3(z.center.x(), z.center.y(), 0.01)), Vec3(z.size.x(), z.size.y(), 0.02),
            {0.0, 0.62, 0.45, 0.5}, q_WA);
  Put(scene_, 0, [&](foxglove::Json& w) { foxglove::SceneUpdate(w, 0, {arena, zone}); });
}

void McapRecord::OnStep(const sim::World& world, const std::map<std::string, TaskKind>& tasks) {
  const double t = world.time();
  const sim::GroundTruth& gt = world.Truth();
  if (!static_written_) StaticScene(), static_written_ = true;
  Transforms(gt, t);
  Vehicles(world, tasks, t);
  Targets(gt, t);
}

void McapRecord::Transforms(const sim::GroundTruth& gt, double t) {
  std::vector<foxglove::Transform> tf;
  tf.reserve(gt.uavs.size() + 2);
  for (const auto& [id, b] : gt.uavs) tf.push_back({kWorld, id, b.p_W, Quat(b.R_WB)});
  tf.push_back({kWorld, "target", gt.target.p_W, Quat(gt.target.R_WB)});
  tf.push_back({kWorld, "ball", gt.ball.p_W, Quat::Identity()});
  Put(tf_, t, [&](foxglove::Json& w) { foxglove::FrameTransforms(w, t, tf); });
}

// Each vehicle: its pose and state channels, and a box coloured by its task with its name.
void McapRecord::Vehicles(const sim::World& world, const std::map<std::string, TaskKind>& tasks, double t) {
  std::vector<Entity> entities;
  std::size_t index = 0;
  for (const UavConfig& u : s_.uavs) {
    const VehicleState st = world.State(u.id);
    const sim::BodyTruth& b = world.Truth().uavs.at(u.id);
    const auto it = tasks.find(u.id);
    const TaskKind task = it == tasks.end() ? TaskKind::kIdle : it->second;
    Put(pose_.at(u.id), t, [&](foxglove::Json& w) { foxglove::PoseInFrame(w, t, kWorld, b.p_W, Quat(b.R_WB)); });
    Put(state_.at(u.id), t, [&](foxglove::Json& w) { UavState(w, t, task, st); });
    Entity e(t, u.id, u.id);
    e.Cube(Vec3::Zero(), kVehicleBox, Of(TaskColor(task)))
        .Text(Vec3(0, 0, 0.8), u.id + " " + ToString(task), 14, Of(VehicleColor(index)))
        .Meta("task", ToString(task));
    entities.push_back(std::move(e));
    ++index;
  }
  Put(scene_, t, [&](foxglove::Json& w) { foxglove::SceneUpdate(w, t, entities); });
}

// The target drone, the ball on its tether (the tether while the link holds), and the balloons
// still standing (a popped one's entity deleted).
void McapRecord::Targets(const sim::GroundTruth& gt, double t) {
  std::vector<Entity> entities;
  std::vector<std::string> deleted;
  Entity target(t, "target", "target");
  target.Cube(Vec3::Zero(), kTargetBox, {0.25, 0.25, 0.25, 1});
  entities.push_back(std::move(target));
  Entity ball(t, kWorld, "ball");
  ball.Sphere(gt.ball.p_W, kBallShown, Of(ClassColor(DetectionClass::kBall)));
  if (gt.ball_attached) ball.Line({gt.target.p_W, gt.ball.p_W}, 0.02, {0.1, 0.1, 0.1, 1});
  entities.push_back(std::move(ball));
  balloon_shown_.resize(gt.balloons_W.size(), false);
  for (std::size_t i = 0; i < gt.balloons_W.size(); ++i) {
    const bool popped = i < gt.balloon_popped.size() && gt.balloon_popped[i];
    const std::string id = "balloon/" + std::to_string(i);
    if (popped) {
      if (balloon_shown_[i]) deleted.push_back(id);
      balloon_shown_[i] = false;
      continue;
    }
    if (balloon_shown_[i]) continue;  // a balloon stands still: drawn once
    const Vec3& c = gt.balloons_W[i];
    Entity e(t, kWorld, id);
    Rgba balloon = Of(ClassColor(DetectionClass::kBalloon));
    balloon.a = 0.9;
    e.Sphere(c, s_.balloons.diameter, balloon).Line({Vec3(c.x(), c.y(), 0), c}, 0.03, {0.4, 0.4, 0.4, 1});
    entities.push_back(std::move(e));
    balloon_shown_[i] = true;
  }
  Put(scene_, t, [&](foxglove::Json& w) { foxglove::SceneUpdate(w, t, entities, deleted); });
}

bool McapRecord::FrameDue(const std::string& uav, const std::string& camera, double t) const {
  const auto it = cameras_.find(uav + "/" + camera);
  return it == cameras_.end() || t - it->second.last_t >= kFrameEvery - 1e-9;
}

// The frame as JPEG, its detections drawn as annotations, and the camera's pose in the frame tree.
void McapRecord::OnCameraFrame(const Detections& d, const cv::Mat& bgr) {
  const std::string frame = d.uav + "/" + d.camera;
  CameraChannels& c = cameras_[frame];
  if (c.image == 0) {
    c.image = writer_.AddChannel(image_schema_, "/" + frame + "/image", "json");
    c.annotations = writer_.AddChannel(annotations_schema_, "/" + frame + "/annotations", "json");
  }
  const double t = d.t_capture;
  c.last_t = t;
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, kJpegQuality});
  const std::string data = Base64(std::string(jpeg.begin(), jpeg.end()));
  Put(c.image, t, [&](foxglove::Json& w) { foxglove::CompressedImage(w, t, frame, "jpeg", data); });
  KeepStill(d, bgr);
  foxglove::Annotations a(t);
  for (const Detection& det : d.items) {
    const Rgba color = Of(ClassColor(det.cls));
    if (det.radius_px > 0)
      a.Circle(det.center_px, 2 * det.radius_px, color);
    else
      a.Box(det.center_px, det.box_px, color);
    char label[64];
    std::snprintf(label, sizeof label, det.range > 0 ? "%s %.0f%% %.1f m" : "%s %.0f%%", ToString(det.cls),
                  100 * det.confidence, det.range);
    a.Label(det.center_px + Vec2(0, -det.box_px.y() / 2 - det.radius_px - 4), label, color);
  }
  Put(c.annotations, t, [&](foxglove::Json& w) { a.Write(w); });
  Put(tf_, t, [&](foxglove::Json& w) { foxglove::FrameTransforms(w, t, {{kWorld, frame, d.X_WC.p, Quat(d.X_WC.R)}}); });
}

// The report's copy of the frame: at most kStillWidth wide, so that a camera run's report stays
// a few megabytes (run.mcap keeps the frame whole).
void McapRecord::KeepStill(const Detections& d, const cv::Mat& bgr) {
  cv::Mat small = bgr;
  if (bgr.cols > kStillWidth) {
    const double f = static_cast<double>(kStillWidth) / bgr.cols;
    cv::resize(bgr, small, cv::Size(), f, f, cv::INTER_AREA);
  }
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, kStillQuality});
  stills_.push_back({d.uav, d.camera, d.t_capture, std::string(jpeg.begin(), jpeg.end())});
}

void McapRecord::OnEvent(const nlohmann::json& event) {
  const double t = event.value("t", 0.0);
  const std::string kind = event.value("kind", std::string());
  const std::string uav = event.value("uav", std::string());
  const std::string text = EventText(event);
  Put(events_, t, [&](foxglove::Json& w) { foxglove::Log(w, t, LevelOf(kind), text, uav.empty() ? "sim" : uav); });
}

}  // namespace interceptor
