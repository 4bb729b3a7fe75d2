interceptor_library(guidance
  SOURCES avoidance.cc collision_cone.cc geofence.cc gripper_design.cc head_on.cc los_laws.cc mixer.cc sac.cc
  PUBLIC_DEPS interceptor::core
  PRIVATE_DEPS Qhull::qhull_r)
