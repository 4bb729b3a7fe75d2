interceptor_library(mission
  SOURCES agent.cc knowledge.cc mission_config.cc tasks.cc
  PUBLIC_DEPS interceptor::guidance interceptor::estimation interceptor::comms)
