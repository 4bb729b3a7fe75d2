add_library(app_lib STATIC camera_rig.cc campaign_stats.cc failure_taxonomy.cc lockstep.cc mcap_record.cc palette.cc perception_mode.cc distributed.cc cmd_distributed.cc mission_record.cc plot.cc randomize.cc report.cc runner.cc cmd_perception.cc cmd_config.cc cmd_design.cc cmd_export.cc cmd_campaign.cc cmd_run.cc cmd_sim.cc cmd_vehicle.cc run_folder.cc vehicle_link.cc)
target_include_directories(app_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(app_lib PUBLIC interceptor::core interceptor::comms_dds interceptor::guidance interceptor::sim interceptor::oms interceptor::perception interceptor::vehicle interceptor::record OpenCV::core OpenCV::imgproc OpenCV::imgcodecs CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::PLPLOT OpenSSL::Crypto)
interceptor_warnings(app_lib)
interceptor_unity(app_lib)

# --version names the commit: version.cc is rewritten at every build where the commit changed.
add_custom_target(interceptor_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/version.cc
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/Version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cc)
add_executable(interceptor main.cc ${CMAKE_CURRENT_BINARY_DIR}/version.cc)
add_dependencies(interceptor interceptor_version)
target_link_libraries(interceptor PRIVATE app_lib)
interceptor_warnings(interceptor)
