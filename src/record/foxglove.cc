#include "record/foxglove.h"

#include <cmath>

namespace interceptor::foxglove {

const char* Name(Schema s) {
  switch (s) {
    case Schema::kFrameTransforms: return "foxglove.FrameTransforms";
    case Schema::kSceneUpdate: return "foxglove.SceneUpdate";
    case Schema::kLog: return "foxglove.Log";
    case Schema::kPoseInFrame: return "foxglove.PoseInFrame";
    case Schema::kCompressedImage: return "foxglove.CompressedImage";
    case Schema::kImageAnnotations: return "foxglove.ImageAnnotations";
  }
  return "";
}

// The top level of each message: its fields by JSON type. Foxglove's panels know the messages by
// the schema's name; the fields below it are those of the published schema.
std::string JsonSchema(Schema s) {
  const auto object = [&](nlohmann::json properties) {
    nlohmann::json required = nlohmann::json::array();
    for (const auto& [k, v] : properties.items()) required.push_back(k);
    return nlohmann::json{{"title", Name(s)},
                          {"$comment", "the message of https://docs.foxglove.dev/docs/sdk/schemas"},
                          {"type", "object"},
                          {"properties", properties},
                          {"required", required}}
        .dump();
  };
  const nlohmann::json obj = {{"type", "object"}}, arr = {{"type", "array"}}, str = {{"type", "string"}};
  switch (s) {
    case Schema::kFrameTransforms: return object({{"transforms", arr}});
    case Schema::kSceneUpdate: return object({{"deletions", arr}, {"entities", arr}});
    case Schema::kLog:
      return object({{"timestamp", obj},
                     {"level", {{"type", "integer"}}},
                     {"message", str},
                     {"name", str},
                     {"file", str},
                     {"line", {{"type", "integer"}}}});
    case Schema::kPoseInFrame: return object({{"timestamp", obj}, {"frame_id", str}, {"pose", obj}});
    case Schema::kCompressedImage:
      return object({{"timestamp", obj},
                     {"frame_id", str},
                     {"data", {{"type", "string"}, {"contentEncoding", "base64"}}},
                     {"format", str}});
    case Schema::kImageAnnotations: return object({{"circles", arr}, {"points", arr}, {"texts", arr}});
  }
  return "{}";
}

nlohmann::json Time(double t_s) {
  const double clamped = std::max(0.0, t_s);
  auto sec = static_cast<long long>(std::floor(clamped));
  auto nsec = static_cast<long long>(std::llround((clamped - static_cast<double>(sec)) * 1e9));
  if (nsec >= 1000000000) ++sec, nsec -= 1000000000;
  return {{"sec", sec}, {"nsec", nsec}};
}

nlohmann::json Vector3(const Vec3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
nlohmann::json Quaternion(const Quat& q) { return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}; }
nlohmann::json PoseJson(const Vec3& p, const Quat& q) {
  return {{"position", Vector3(p)}, {"orientation", Quaternion(q)}};
}
nlohmann::json Color(const Rgba& c) { return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }

nlohmann::json FrameTransform(double t_s, const std::string& parent, const std::string& child, const Vec3& p,
                              const Quat& q) {
  return {{"timestamp", Time(t_s)},
          {"parent_frame_id", parent},
          {"child_frame_id", child},
          {"translation", Vector3(p)},
          {"rotation", Quaternion(q)}};
}

nlohmann::json Log(double t_s, LogLevel level, const std::string& message, const std::string& name) {
  return {{"timestamp", Time(t_s)},
          {"level", static_cast<int>(level)},
          {"message", message},
          {"name", name},
          {"file", ""},
          {"line", 0}};
}

Entity::Entity(double t_s, const std::string& frame, const std::string& id) {
  const auto empty = nlohmann::json::array();
  j_ = {{"timestamp", Time(t_s)}, {"frame_id", frame},  {"id", id},        {"lifetime", {{"sec", 0}, {"nsec", 0}}},
        {"frame_locked", false},  {"metadata", empty},  {"arrows", empty}, {"cubes", empty},
        {"spheres", empty},       {"cylinders", empty}, {"lines", empty},  {"triangles", empty},
        {"texts", empty},         {"models", empty}};
}

Entity& Entity::Cube(const Vec3& center, const Vec3& size, const Rgba& color, const Quat& q) {
  j_["cubes"].push_back({{"pose", PoseJson(center, q)}, {"size", Vector3(size)}, {"color", Color(color)}});
  return *this;
}

Entity& Entity::Sphere(const Vec3& center, double diameter, const Rgba& color) {
  j_["spheres"].push_back(
      {{"pose", PoseJson(center)}, {"size", Vector3(Vec3::Constant(diameter))}, {"color", Color(color)}});
  return *this;
}

Entity& Entity::Line(const std::vector<Vec3>& points, double thickness, const Rgba& color, bool closed) {
  nlohmann::json pts = nlohmann::json::array();
  for (const Vec3& p : points) pts.push_back(Vector3(p));
  j_["lines"].push_back({{"type", closed ? 1 : 0},
                         {"pose", PoseJson(Vec3::Zero())},
                         {"thickness", thickness},
                         {"scale_invariant", false},
                         {"points", pts},
                         {"color", Color(color)},
                         {"colors", nlohmann::json::array()},
                         {"indices", nlohmann::json::array()}});
  return *this;
}

Entity& Entity::Text(const Vec3& at, const std::string& text, double font_size, const Rgba& color) {
  j_["texts"].push_back({{"pose", PoseJson(at)},
                         {"billboard", true},
                         {"font_size", font_size},
                         {"scale_invariant", true},
                         {"color", Color(color)},
                         {"text", text}});
  return *this;
}

Entity& Entity::Meta(const std::string& key, const std::string& value) {
  j_["metadata"].push_back({{"key", key}, {"value", value}});
  return *this;
}

namespace {
nlohmann::json Point2(const Vec2& p) { return {{"x", p.x()}, {"y", p.y()}}; }
}  // namespace

Annotations& Annotations::Circle(const Vec2& center_px, double diameter_px, const Rgba& color) {
  circles_.push_back({{"timestamp", Time(t_s_)},
                      {"position", Point2(center_px)},
                      {"diameter", diameter_px},
                      {"thickness", 2.0},
                      {"fill_color", Color({0, 0, 0, 0})},
                      {"outline_color", Color(color)}});
  return *this;
}

Annotations& Annotations::Box(const Vec2& center_px, const Vec2& size_px, const Rgba& color) {
  const Vec2 h = size_px / 2;
  nlohmann::json corners = nlohmann::json::array();
  for (const Vec2& c : {Vec2(-h.x(), -h.y()), Vec2(h.x(), -h.y()), Vec2(h.x(), h.y()), Vec2(-h.x(), h.y())})
    corners.push_back(Point2(center_px + c));
  points_.push_back({{"timestamp", Time(t_s_)},
                     {"type", 2},  // LINE_LOOP
                     {"points", corners},
                     {"outline_color", Color(color)},
                     {"outline_colors", nlohmann::json::array()},
                     {"fill_color", Color({0, 0, 0, 0})},
                     {"thickness", 2.0}});
  return *this;
}

Annotations& Annotations::Label(const Vec2& at_px, const std::string& text, const Rgba& color) {
  texts_.push_back({{"timestamp", Time(t_s_)},
                    {"position", Point2(at_px)},
                    {"text", text},
                    {"font_size", 12.0},
                    {"text_color", Color(color)},
                    {"background_color", Color({0, 0, 0, 0.5})}});
  return *this;
}

nlohmann::json Annotations::json() const {
  return {{"timestamp", Time(t_s_)}, {"circles", circles_}, {"points", points_}, {"texts", texts_}};
}

nlohmann::json CompressedImage(double t_s, const std::string& frame, const std::string& format,
                               const std::string& base64_data) {
  return {{"timestamp", Time(t_s)}, {"frame_id", frame}, {"data", base64_data}, {"format", format}};
}

nlohmann::json SceneUpdate(double t_s, const std::vector<Entity>& entities, const std::vector<std::string>& deleted) {
  nlohmann::json d = nlohmann::json::array(), e = nlohmann::json::array();
  for (const std::string& id : deleted) d.push_back({{"timestamp", Time(t_s)}, {"type", 0}, {"id", id}});
  for (const Entity& x : entities) e.push_back(x.json());
  return {{"deletions", d}, {"entities", e}};
}

}  // namespace interceptor::foxglove
