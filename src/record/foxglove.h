// Foxglove's published message schemas (https://docs.foxglove.dev/docs/sdk/schemas), as JSON
// messages: the schema's name and a JSON Schema of it for the MCAP Schema record, and builders
// for the messages a mission log carries. Every field a schema requires is written (empty where
// unused): tests/record/mcap_oracle_test.sh validates each message against @foxglove/schemas.
// Times are simulated seconds; frames and positions are the world frame W (x east, y north,
// z up), which Foxglove's 3D panel shows as it is.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/frames.h"

namespace interceptor::foxglove {

// The schemas this layer writes.
enum class Schema { kFrameTransforms, kSceneUpdate, kLog, kPoseInFrame, kCompressedImage, kImageAnnotations };
const char* Name(Schema s);        // "foxglove.FrameTransforms", ...
std::string JsonSchema(Schema s);  // the MCAP schema record's data ("jsonschema" encoding)

struct Rgba {
  double r = 0, g = 0, b = 0, a = 1;
};

nlohmann::json Time(double t_s);  // {sec, nsec}
nlohmann::json Vector3(const Vec3& v);
nlohmann::json Quaternion(const Quat& q);
nlohmann::json PoseJson(const Vec3& p, const Quat& q = Quat::Identity());
nlohmann::json Color(const Rgba& c);

nlohmann::json FrameTransform(double t_s, const std::string& parent, const std::string& child, const Vec3& p,
                              const Quat& q);

// The log's levels, Foxglove's numbers.
enum class LogLevel { kDebug = 1, kInfo = 2, kWarning = 3, kError = 4 };
nlohmann::json Log(double t_s, LogLevel level, const std::string& message, const std::string& name);

// A scene entity with its primitives; Add* append to it.
class Entity {
 public:
  Entity(double t_s, const std::string& frame, const std::string& id);
  Entity& Cube(const Vec3& center, const Vec3& size, const Rgba& color, const Quat& q = Quat::Identity());
  Entity& Sphere(const Vec3& center, double diameter, const Rgba& color);
  // A polyline through the points; closed joins the last to the first.
  Entity& Line(const std::vector<Vec3>& points, double thickness, const Rgba& color, bool closed = false);
  Entity& Text(const Vec3& at, const std::string& text, double font_size, const Rgba& color);
  Entity& Meta(const std::string& key, const std::string& value);
  const nlohmann::json& json() const { return j_; }

 private:
  nlohmann::json j_;
};

// A camera image's annotations, in pixels: circles (round targets), boxes, labels.
class Annotations {
 public:
  explicit Annotations(double t_s) : t_s_(t_s) {}
  Annotations& Circle(const Vec2& center_px, double diameter_px, const Rgba& color);
  Annotations& Box(const Vec2& center_px, const Vec2& size_px, const Rgba& color);
  Annotations& Label(const Vec2& at_px, const std::string& text, const Rgba& color);
  nlohmann::json json() const;  // foxglove.ImageAnnotations

 private:
  double t_s_;
  nlohmann::json circles_ = nlohmann::json::array(), points_ = nlohmann::json::array(),
                 texts_ = nlohmann::json::array();
};

// foxglove.CompressedImage of already encoded bytes ("jpeg", "png"), base64 in the JSON.
nlohmann::json CompressedImage(double t_s, const std::string& frame, const std::string& format,
                               const std::string& base64_data);

// A scene update: these entities replace those of the same id; `deleted` ids are removed.
nlohmann::json SceneUpdate(double t_s, const std::vector<Entity>& entities,
                           const std::vector<std::string>& deleted = {});

}  // namespace interceptor::foxglove
