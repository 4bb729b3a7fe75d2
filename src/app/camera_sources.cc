#include "app/camera_sources.h"

#include "core/error.h"

namespace interceptor {

std::map<sim::CameraKind, std::string> ParseCameraList(const std::string& text, const std::string& option) {
  std::map<sim::CameraKind, std::string> out;
  std::size_t at = 0;
  while (at < text.size()) {
    // The next entry begins at the first ",<camera>=" after this one's "=".
    const std::size_t eq = text.find('=', at);
    if (eq == std::string::npos) throw InputError(option + " " + text + ": give CAMERA=VALUE (hand, gimbal or down)");
    std::size_t end = text.size();
    for (const sim::CameraKind k : sim::kCameraKinds) {
      std::string start(",");
      start += sim::ToString(k);
      start += '=';
      const std::size_t next = text.find(start, eq);
      if (next != std::string::npos && next < end) end = next;
    }
    const std::string name = text.substr(at, eq - at), value = text.substr(eq + 1, end - eq - 1);
    const std::optional<sim::CameraKind> k = sim::ParseCameraKind(name);
    if (!k) throw InputError(option + ": " + name + " is no camera (hand, gimbal or down)");
    if (value.empty()) throw InputError(option + ": " + name + "= gives nothing");
    if (!out.emplace(*k, value).second) throw InputError(option + ": " + name + " twice");
    at = end == text.size() ? end : end + 1;
  }
  return out;
}

devices::CameraCalibration IdealCalibration(const Scenario& s, sim::CameraKind k) {
  const CameraConfig& c = sim::CameraConfigOf(s, k);
  devices::CameraCalibration cal;
  cal.K = CameraIntrinsics::FromHorizontalFov(c.width, c.height, c.hfov);
  return cal;
}

std::map<sim::CameraKind, devices::CameraCalibration> CalibrationsFor(
    const Scenario& s, const std::map<sim::CameraKind, std::string>& sources,
    const std::map<sim::CameraKind, std::string>& files) {
  std::map<sim::CameraKind, devices::CameraCalibration> out;
  for (const auto& [k, file] : files)
    if (!sources.count(k))
      throw InputError("--calibration: " + std::string(sim::ToString(k)) + " has no --camera source");
  for (const auto& [k, source] : sources) {
    const auto f = files.find(k);
    out[k] = f == files.end() ? IdealCalibration(s, k) : devices::ReadCalibration(f->second);
  }
  return out;
}

}  // namespace interceptor
