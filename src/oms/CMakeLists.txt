interceptor_library(oms
  SOURCES master.cc
  PUBLIC_DEPS interceptor::mission)
