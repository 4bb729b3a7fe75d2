# The fleet's messages and vocabulary (as a ROS 2 interface package is to its nodes): the mission
# and the transports both build on it; it knows core only.
interceptor_library(msgs
  SOURCES vocabulary.cc
  PUBLIC_DEPS interceptor::core)
