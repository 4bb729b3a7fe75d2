interceptor_library(guidance
  SOURCES collision_cone.cc gripper_design.cc
  PUBLIC_DEPS interceptor::core)
