interceptor_library(sim
  SOURCES autopilot.cc camera_effects.cc gl_context.cc mjcf.cc oracle.cc renderer.cc world.cc
  PUBLIC_DEPS interceptor::core
  PRIVATE_DEPS mujoco::mujoco OpenCV::core OpenCV::imgproc ${CMAKE_DL_LIBS})
