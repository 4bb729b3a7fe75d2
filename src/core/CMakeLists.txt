# The default scenario is compiled in, so `interceptor run` needs no file on disk.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/challenge1.yaml)
file(READ ${PROJECT_SOURCE_DIR}/config/challenge1.yaml INTERCEPTOR_DEFAULT_SCENARIO)
configure_file(default_scenario.cc.in ${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cc @ONLY)

interceptor_library(core
  SOURCES camera_model.cc clock.cc error.cc file_io.cc figure_eight.cc frame_stamp.cc frames.cc log.cc names.cc rng.cc scenario.cc stats.cc
          ${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cc
  PUBLIC_DEPS Eigen3::Eigen spdlog::spdlog fmt::fmt
  PRIVATE_DEPS yaml-cpp)
