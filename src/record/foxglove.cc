#include "record/foxglove.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <nlohmann/json.hpp>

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

void Key(Json& w, std::string_view key) { w.Key(key.data(), static_cast<rapidjson::SizeType>(key.size())); }
void String(Json& w, std::string_view text) { w.String(text.data(), static_cast<rapidjson::SizeType>(text.size())); }
void Number(Json& w, double v) {
  if (std::isfinite(v))
    w.Double(v);
  else
    w.Null();
}

namespace {
// "key": number, and the like, for the fields below.
void Field(Json& w, std::string_view key, double v) { Key(w, key), Number(w, v); }
void Field(Json& w, std::string_view key, int v) { Key(w, key), w.Int(v); }
void Field(Json& w, std::string_view key, bool v) { Key(w, key), w.Bool(v); }
void Field(Json& w, std::string_view key, std::string_view text) { Key(w, key), String(w, text); }
void Field(Json& w, std::string_view key, const char* text) { Field(w, key, std::string_view(text)); }
void EmptyArray(Json& w, std::string_view key) { Key(w, key), w.StartArray(), w.EndArray(); }
void Point2(Json& w, std::string_view key, const Vec2& p) {
  Key(w, key);
  w.StartObject();
  Field(w, "x", p.x()), Field(w, "y", p.y());
  w.EndObject();
}
void TimeField(Json& w, double t_s) { Key(w, "timestamp"), Time(w, t_s); }
void ColorField(Json& w, std::string_view key, const Rgba& c) { Key(w, key), Color(w, c); }
void PoseField(Json& w, const Vec3& p, const Quat& q = Quat::Identity()) { Key(w, "pose"), Pose(w, p, q); }
}  // namespace

void Time(Json& w, double t_s) {
  const double clamped = std::max(0.0, t_s);
  auto sec = static_cast<std::int64_t>(std::floor(clamped));
  auto nsec = static_cast<std::int64_t>(std::llround((clamped - static_cast<double>(sec)) * 1e9));
  if (nsec >= 1000000000) ++sec, nsec -= 1000000000;
  w.StartObject();
  Key(w, "sec"), w.Int64(sec);
  Key(w, "nsec"), w.Int64(nsec);
  w.EndObject();
}

void Vector3(Json& w, const Vec3& v) {
  w.StartObject();
  Field(w, "x", v.x()), Field(w, "y", v.y()), Field(w, "z", v.z());
  w.EndObject();
}

void Quaternion(Json& w, const Quat& q) {
  w.StartObject();
  Field(w, "x", q.x()), Field(w, "y", q.y()), Field(w, "z", q.z()), Field(w, "w", q.w());
  w.EndObject();
}

void Pose(Json& w, const Vec3& p, const Quat& q) {
  w.StartObject();
  Key(w, "position"), Vector3(w, p);
  Key(w, "orientation"), Quaternion(w, q);
  w.EndObject();
}

void Color(Json& w, const Rgba& c) {
  w.StartObject();
  Field(w, "r", c.r), Field(w, "g", c.g), Field(w, "b", c.b), Field(w, "a", c.a);
  w.EndObject();
}

void FrameTransforms(Json& w, double t_s, const std::vector<Transform>& transforms) {
  w.StartObject();
  Key(w, "transforms");
  w.StartArray();
  for (const Transform& x : transforms) {
    w.StartObject();
    TimeField(w, t_s);
    Field(w, "parent_frame_id", x.parent), Field(w, "child_frame_id", x.child);
    Key(w, "translation"), Vector3(w, x.p);
    Key(w, "rotation"), Quaternion(w, x.q);
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
}

void PoseInFrame(Json& w, double t_s, std::string_view frame, const Vec3& p, const Quat& q) {
  w.StartObject();
  TimeField(w, t_s);
  Field(w, "frame_id", frame);
  PoseField(w, p, q);
  w.EndObject();
}

void Log(Json& w, double t_s, LogLevel level, std::string_view message, std::string_view name) {
  w.StartObject();
  TimeField(w, t_s);
  Field(w, "level", static_cast<int>(level));
  Field(w, "message", message), Field(w, "name", name), Field(w, "file", "");
  Field(w, "line", 0);
  w.EndObject();
}

void CompressedImage(Json& w, double t_s, std::string_view frame, std::string_view format,
                     std::string_view base64_data) {
  w.StartObject();
  TimeField(w, t_s);
  Field(w, "frame_id", frame), Field(w, "data", base64_data), Field(w, "format", format);
  w.EndObject();
}

Entity& Entity::Cube(const Vec3& center, const Vec3& size, const Rgba& color, const Quat& q) {
  cubes_.push_back({center, size, q, color});
  return *this;
}

Entity& Entity::Sphere(const Vec3& center, double diameter, const Rgba& color) {
  spheres_.push_back({center, diameter, color});
  return *this;
}

Entity& Entity::Line(std::vector<Vec3> points, double thickness, const Rgba& color, bool closed) {
  lines_.push_back({std::move(points), thickness, color, closed});
  return *this;
}

Entity& Entity::Text(const Vec3& at, std::string text, double font_size, const Rgba& color) {
  texts_.push_back({at, std::move(text), font_size, color});
  return *this;
}

Entity& Entity::Meta(std::string key, std::string value) {
  metadata_.emplace_back(std::move(key), std::move(value));
  return *this;
}

namespace {
// An array field of `items`, each written as an object by `write`.
template <typename T, typename F>
void Objects(Json& w, std::string_view key, const std::vector<T>& items, F write) {
  Key(w, key);
  w.StartArray();
  for (const T& x : items) {
    w.StartObject();
    write(x);
    w.EndObject();
  }
  w.EndArray();
}
}  // namespace

void Entity::Write(Json& w) const {
  w.StartObject();
  TimeField(w, t_s_);
  Field(w, "frame_id", frame_), Field(w, "id", id_);
  Key(w, "lifetime"), Time(w, 0);
  Field(w, "frame_locked", false);
  Objects(w, "metadata", metadata_, [&](const auto& kv) { Field(w, "key", kv.first), Field(w, "value", kv.second); });
  EmptyArray(w, "arrows");
  Objects(w, "cubes", cubes_, [&](const Box& b) {
    PoseField(w, b.center, b.q);
    Key(w, "size"), Vector3(w, b.size);
    ColorField(w, "color", b.color);
  });
  Objects(w, "spheres", spheres_, [&](const Ball& b) {
    PoseField(w, b.center);
    Key(w, "size"), Vector3(w, Vec3::Constant(b.diameter));
    ColorField(w, "color", b.color);
  });
  EmptyArray(w, "cylinders");
  Objects(w, "lines", lines_, [&](const Polyline& l) {
    Field(w, "type", l.closed ? 1 : 0);
    PoseField(w, Vec3::Zero());
    Field(w, "thickness", l.thickness), Field(w, "scale_invariant", false);
    Key(w, "points");
    w.StartArray();
    for (const Vec3& p : l.points) Vector3(w, p);
    w.EndArray();
    ColorField(w, "color", l.color);
    EmptyArray(w, "colors"), EmptyArray(w, "indices");
  });
  EmptyArray(w, "triangles");
  Objects(w, "texts", texts_, [&](const Label& t) {
    PoseField(w, t.at);
    Field(w, "billboard", true), Field(w, "font_size", t.font_size), Field(w, "scale_invariant", true);
    ColorField(w, "color", t.color);
    Field(w, "text", t.text);
  });
  EmptyArray(w, "models");
  w.EndObject();
}

void SceneUpdate(Json& w, double t_s, const std::vector<Entity>& entities, const std::vector<std::string>& deleted) {
  w.StartObject();
  Objects(w, "deletions", deleted, [&](const std::string& id) {
    TimeField(w, t_s);
    Field(w, "type", 0), Field(w, "id", id);
  });
  Key(w, "entities");
  w.StartArray();
  for (const Entity& e : entities) e.Write(w);
  w.EndArray();
  w.EndObject();
}

Annotations& Annotations::Circle(const Vec2& center_px, double diameter_px, const Rgba& color) {
  circles_.push_back({center_px, Vec2(diameter_px, diameter_px), color});
  return *this;
}

Annotations& Annotations::Box(const Vec2& center_px, const Vec2& size_px, const Rgba& color) {
  boxes_.push_back({center_px, size_px, color});
  return *this;
}

Annotations& Annotations::Label(const Vec2& at_px, std::string text, const Rgba& color) {
  texts_.push_back({at_px, std::move(text), color});
  return *this;
}

void Annotations::Write(Json& w) const {
  const Rgba clear{0, 0, 0, 0};
  w.StartObject();
  TimeField(w, t_s_);
  Objects(w, "circles", circles_, [&](const Mark& c) {
    TimeField(w, t_s_);
    Point2(w, "position", c.center_px);
    Field(w, "diameter", c.size_px.x()), Field(w, "thickness", 2.0);
    ColorField(w, "fill_color", clear), ColorField(w, "outline_color", c.color);
  });
  Objects(w, "points", boxes_, [&](const Mark& b) {
    TimeField(w, t_s_);
    Field(w, "type", 2);  // LINE_LOOP
    const Vec2 h = b.size_px / 2;
    Key(w, "points");
    w.StartArray();
    for (const Vec2& c : {Vec2(-h.x(), -h.y()), Vec2(h.x(), -h.y()), Vec2(h.x(), h.y()), Vec2(-h.x(), h.y())}) {
      w.StartObject();
      Field(w, "x", b.center_px.x() + c.x()), Field(w, "y", b.center_px.y() + c.y());
      w.EndObject();
    }
    w.EndArray();
    ColorField(w, "outline_color", b.color);
    EmptyArray(w, "outline_colors");
    ColorField(w, "fill_color", clear);
    Field(w, "thickness", 2.0);
  });
  Objects(w, "texts", texts_, [&](const Text& t) {
    TimeField(w, t_s_);
    Point2(w, "position", t.at_px);
    Field(w, "text", t.text), Field(w, "font_size", 12.0);
    ColorField(w, "text_color", t.color), ColorField(w, "background_color", {0, 0, 0, 0.5});
  });
  w.EndObject();
}

}  // namespace interceptor::foxglove
