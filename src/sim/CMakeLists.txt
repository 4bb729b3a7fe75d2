interceptor_library(sim
  SOURCES autopilot.cc camera_effects.cc camera_stream.cc gl_context.cc mjcf.cc oracle.cc renderer.cc world.cc
  PUBLIC_DEPS interceptor::core OpenCV::core OpenCV::videoio
  PRIVATE_DEPS mujoco::mujoco OpenCV::imgproc ${CMAKE_DL_LIBS})
