// Where an agent's cameras are and how they are calibrated: the command line's
// `--camera hand=SOURCE[,gimbal=SOURCE][,down=SOURCE]` and `--calibration hand=FILE[,...]`.
// A SOURCE is what OpenCV's VideoCapture opens (devices/video_source.h); a GStreamer pipeline has
// commas of its own, so an entry ends only where ",hand=", ",gimbal=" or ",down=" begins the next.
// A camera without a calibration file is the scenario's ideal one (its size and field of view,
// no distortion). Guarded by tests/app/camera_sources_test.cc.
#pragma once

#include <map>
#include <string>

#include "core/scenario.h"
#include "devices/camera_calibration.h"
#include "sim/world.h"

namespace interceptor {

// Throws InputError (naming `option`) on an unknown camera, an empty value or a camera twice.
std::map<sim::CameraKind, std::string> ParseCameraList(const std::string& text, const std::string& option);

// Each camera of `sources`' calibration: its file's (`files`), else the scenario's ideal camera.
// Throws InputError for a file of a camera that has no source, or one that will not read.
std::map<sim::CameraKind, devices::CameraCalibration> CalibrationsFor(
    const Scenario& s, const std::map<sim::CameraKind, std::string>& sources,
    const std::map<sim::CameraKind, std::string>& files);

// The scenario's camera k as a calibration: the pinhole of its size and field of view.
devices::CameraCalibration IdealCalibration(const Scenario& s, sim::CameraKind k);

}  // namespace interceptor
