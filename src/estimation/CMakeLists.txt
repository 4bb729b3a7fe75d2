interceptor_library(estimation
  SOURCES path_fit.cc standoff.cc target_ekf.cc
  PUBLIC_DEPS interceptor::core)
