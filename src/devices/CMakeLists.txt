# The edge layer to a real airframe's devices (cameras; the manipulator's controller): it knows
# core only; only app wires it to the autonomy.
interceptor_library(devices
  SOURCES camera_calibration.cc manipulator_controller.cc manipulator_link.cc manipulator_protocol.cc video_source.cc
  PUBLIC_DEPS interceptor::core OpenCV::core OpenCV::videoio
  PRIVATE_DEPS OpenCV::imgproc OpenCV::imgcodecs OpenCV::calib3d)
