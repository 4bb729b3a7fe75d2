add_library(app_lib STATIC base64.cc camera_sources.cc html_page.cc people_text.cc campaign_report.cc invocation.cc replay.cc camera_rig.cc campaign_stats.cc failure_taxonomy.cc lockstep.cc mcap_record.cc palette.cc perception_mode.cc distributed.cc cmd_distributed.cc mission_record.cc plot.cc randomize.cc report.cc runner.cc cmd_perception.cc cmd_config.cc cmd_design.cc cmd_export.cc cmd_campaign.cc cmd_run.cc cmd_sim.cc cmd_vehicle.cc cmd_camera.cc run_folder.cc vehicle_link.cc)
target_include_directories(app_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(app_lib SYSTEM PRIVATE ${KAINJOW_MUSTACHE_INCLUDE_DIR})
target_link_libraries(app_lib PUBLIC interceptor::core interceptor::comms_dds interceptor::guidance interceptor::sim interceptor::oms interceptor::perception interceptor::vehicle interceptor::devices interceptor::record OpenCV::core OpenCV::imgproc OpenCV::imgcodecs OpenCV::videoio CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::PLPLOT OpenSSL::Crypto)
interceptor_warnings(app_lib)
interceptor_unity(app_lib)

# report.html's template and script, and the browser library it inlines, compiled into the
# binary (cmake/EmbedText.cmake), so that a run writes its report from the binary alone.
set(INTERCEPTOR_THREE_DIR ${PROJECT_SOURCE_DIR}/tools/report/node_modules/three)
if(NOT EXISTS ${INTERCEPTOR_THREE_DIR}/build/three.module.min.js)
  message(FATAL_ERROR "three.js is missing from tools/report/node_modules: scripts/install-deps.sh installs it")
endif()
set(embedded_sources)
foreach(pair "kReportTemplate=${CMAKE_CURRENT_SOURCE_DIR}/report/report.html.mustache"
             "kCampaignTemplate=${CMAKE_CURRENT_SOURCE_DIR}/report/campaign.html.mustache"
             "kReplayJs=${CMAKE_CURRENT_SOURCE_DIR}/report/replay.js"
             "kThreeJs=${INTERCEPTOR_THREE_DIR}/build/three.module.min.js"
             "kOrbitControlsJs=${INTERCEPTOR_THREE_DIR}/examples/jsm/controls/OrbitControls.js")
  string(REPLACE "=" ";" pair "${pair}")
  list(GET pair 0 name)
  list(GET pair 1 file)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded_${name}.cc)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out} -DNAME=${name} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    DEPENDS ${file} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake VERBATIM)
  list(APPEND embedded_sources ${out})
endforeach()
add_library(app_embedded STATIC ${embedded_sources})
target_link_libraries(app_lib PUBLIC app_embedded)

# --version names the commit: version.cc is rewritten at every build where the commit changed.
add_custom_target(interceptor_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/version.cc
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/Version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cc)
add_executable(interceptor main.cc ${CMAKE_CURRENT_BINARY_DIR}/version.cc)
add_dependencies(interceptor interceptor_version)
target_link_libraries(interceptor PRIVATE app_lib)
interceptor_warnings(interceptor)
