interceptor_library(sim
  SOURCES autopilot.cc gl_context.cc mjcf.cc oracle.cc renderer.cc world.cc
  PUBLIC_DEPS interceptor::core
  PRIVATE_DEPS mujoco::mujoco ${CMAKE_DL_LIBS})
