// interceptor camera calibrate: a real camera's calibration from chessboard images, by OpenCV's
// calibration, into the file the agent's --camera sources read (devices/camera_calibration.h).
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "core/error.h"
#include "devices/camera_calibration.h"

namespace interceptor {

namespace {

struct CalibrateOptions {
  std::string images, board = "9x6", out;
  double square_m = 0.025;
};

// What was found and calibrated, as JSON on stdout; the file written when calibrated.
void Calibrate(const CalibrateOptions& o) {
  const devices::Chessboard board = devices::ParseBoard(o.board, o.square_m);
  const devices::CalibrationResult r = devices::CalibrateFromImages(o.images, board);
  nlohmann::json j = {{"outcome", devices::ToString(r.outcome)}, {"used", r.used}, {"skipped", r.skipped}};
  if (r.outcome != devices::CalibrationOutcome::kCalibrated) {
    std::cout << j.dump(2) << "\n";
    throw InputError("camera calibrate: " + std::string(devices::ToString(r.outcome)) + ": the board (" + o.board +
                     " inner corners) was found in " + std::to_string(r.used.size()) + " images of " + o.images +
                     ", at least " + std::to_string(devices::kMinCalibrationViews) + " of one size are needed");
  }
  const devices::CameraCalibration& c = r.calibration;
  devices::WriteCalibration(o.out, c);
  j["calibration"] = {{"file", o.out},
                      {"image_width", c.K.width},
                      {"image_height", c.K.height},
                      {"fx", c.K.fx},
                      {"fy", c.K.fy},
                      {"cx", c.K.cx},
                      {"cy", c.K.cy},
                      {"distortion", c.distortion},
                      {"reprojection_error_px", c.reprojection_error_px}};
  std::cout << j.dump(2) << "\n";
}

}  // namespace

void RegisterCameraCommands(CLI::App& app) {
  CLI::App* camera = app.add_subcommand("camera", "A real camera: its calibration");
  camera->require_subcommand(1);
  auto o = std::make_shared<CalibrateOptions>();
  auto* c = camera->add_subcommand(
      "calibrate", "OpenCV's chessboard calibration over a folder of images, written in OpenCV's YAML format");
  c->add_option("--images", o->images, "folder of chessboard images (png, jpg, bmp)")->required();
  c->add_option("--board", o->board, "the board's inner corners, COLUMNSxROWS")->capture_default_str();
  c->add_option("--square-m", o->square_m, "the side of a square [m]")->capture_default_str();
  c->add_option("--out", o->out, "the calibration file to write (YAML)")->required();
  c->callback([o] { Calibrate(*o); });
}

}  // namespace interceptor
