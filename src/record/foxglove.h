// Foxglove's published message schemas (https://docs.foxglove.dev/docs/sdk/schemas), as JSON
// messages: the schema's name and a JSON Schema of it for the MCAP Schema record, and writers
// for the messages a mission log carries. Every field a schema requires is written (empty where
// unused): tests/record/mcap_oracle_test.sh validates each message against @foxglove/schemas.
// The messages go out through RapidJSON's writer (Debian's rapidjson-dev), field by field into
// one buffer, without a document tree: a mission writes ten a tenth of a second.
// Times are simulated seconds; frames and positions are the world frame W (x east, y north,
// z up), which Foxglove's 3D panel shows as it is.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <rapidjson/stringbuffer.h>
#include <rapidjson/writer.h>

#include "core/frames.h"

namespace interceptor::foxglove {

// The schemas this layer writes.
enum class Schema { kFrameTransforms, kSceneUpdate, kLog, kPoseInFrame, kCompressedImage, kImageAnnotations };
const char* Name(Schema s);        // "foxglove.FrameTransforms", ...
std::string JsonSchema(Schema s);  // the MCAP schema record's data ("jsonschema" encoding)

struct Rgba {
  double r = 0, g = 0, b = 0, a = 1;
};

using Json = rapidjson::Writer<rapidjson::StringBuffer>;

// One message's text at a time, in a buffer kept from message to message.
class Message {
 public:
  Message() : writer_(buffer_) {}
  Message(const Message&) = delete;
  Message& operator=(const Message&) = delete;
  // The writer of a new message (the last one's text is gone).
  Json& Begin() {
    buffer_.Clear();
    writer_.Reset(buffer_);
    return writer_;
  }
  // The message written since Begin (whole once its outermost object is closed).
  std::string_view text() const { return {buffer_.GetString(), buffer_.GetSize()}; }

 private:
  rapidjson::StringBuffer buffer_;
  Json writer_;
};

// Values. A number that is not finite is written null (JSON has no NaN).
void Key(Json& w, std::string_view key);
void String(Json& w, std::string_view text);
void Number(Json& w, double v);
void Time(Json& w, double t_s);  // {sec, nsec}
void Vector3(Json& w, const Vec3& v);
void Quaternion(Json& w, const Quat& q);
void Pose(Json& w, const Vec3& p, const Quat& q = Quat::Identity());
void Color(Json& w, const Rgba& c);

// foxglove.FrameTransforms: each child's pose in its parent at t.
struct Transform {
  std::string_view parent, child;
  Vec3 p = Vec3::Zero();
  Quat q = Quat::Identity();
};
void FrameTransforms(Json& w, double t_s, const std::vector<Transform>& transforms);

// foxglove.PoseInFrame.
void PoseInFrame(Json& w, double t_s, std::string_view frame, const Vec3& p, const Quat& q);

// The log's levels, Foxglove's numbers.
enum class LogLevel { kDebug = 1, kInfo = 2, kWarning = 3, kError = 4 };
void Log(Json& w, double t_s, LogLevel level, std::string_view message, std::string_view name);

// foxglove.CompressedImage of already encoded bytes ("jpeg", "png"), base64 in the JSON.
void CompressedImage(Json& w, double t_s, std::string_view frame, std::string_view format,
                     std::string_view base64_data);

// A scene entity with its primitives; the builders append to it.
class Entity {
 public:
  Entity(double t_s, std::string frame, std::string id) : t_s_(t_s), frame_(std::move(frame)), id_(std::move(id)) {}
  Entity& Cube(const Vec3& center, const Vec3& size, const Rgba& color, const Quat& q = Quat::Identity());
  Entity& Sphere(const Vec3& center, double diameter, const Rgba& color);
  // A polyline through the points; closed joins the last to the first.
  Entity& Line(std::vector<Vec3> points, double thickness, const Rgba& color, bool closed = false);
  Entity& Text(const Vec3& at, std::string text, double font_size, const Rgba& color);
  Entity& Meta(std::string key, std::string value);
  void Write(Json& w) const;  // foxglove.SceneEntity

 private:
  struct Box {
    Vec3 center, size;
    Quat q;
    Rgba color;
  };
  struct Ball {
    Vec3 center;
    double diameter;
    Rgba color;
  };
  struct Polyline {
    std::vector<Vec3> points;
    double thickness;
    Rgba color;
    bool closed;
  };
  struct Label {
    Vec3 at;
    std::string text;
    double font_size;
    Rgba color;
  };
  double t_s_;
  std::string frame_, id_;
  std::vector<Box> cubes_;
  std::vector<Ball> spheres_;
  std::vector<Polyline> lines_;
  std::vector<Label> texts_;
  std::vector<std::pair<std::string, std::string>> metadata_;
};

// A scene update: these entities replace those of the same id; `deleted` ids are removed.
void SceneUpdate(Json& w, double t_s, const std::vector<Entity>& entities,
                 const std::vector<std::string>& deleted = {});

// A camera image's annotations, in pixels: circles (round targets), boxes, labels.
class Annotations {
 public:
  explicit Annotations(double t_s) : t_s_(t_s) {}
  Annotations& Circle(const Vec2& center_px, double diameter_px, const Rgba& color);
  Annotations& Box(const Vec2& center_px, const Vec2& size_px, const Rgba& color);
  Annotations& Label(const Vec2& at_px, std::string text, const Rgba& color);
  void Write(Json& w) const;  // foxglove.ImageAnnotations

 private:
  struct Mark {
    Vec2 center_px, size_px;  // a circle's diameter in size_px.x()
    Rgba color;
  };
  struct Text {
    Vec2 at_px;
    std::string text;
    Rgba color;
  };
  double t_s_;
  std::vector<Mark> circles_, boxes_;
  std::vector<Text> texts_;
};

}  // namespace interceptor::foxglove
