interceptor_library(estimation
  SOURCES ball_pass.cc path_fit.cc path_phase.cc solver_summary.cc standoff.cc target_ekf.cc tethered_ball.cc
  PUBLIC_DEPS interceptor::core)
