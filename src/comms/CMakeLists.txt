interceptor_library(comms
  SOURCES bus.cc
  PUBLIC_DEPS interceptor::core)
