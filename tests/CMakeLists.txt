interceptor_test(vocabulary_test msgs/vocabulary_test.cc interceptor::msgs)
interceptor_test(frames_test core/frames_test.cc interceptor::core)
interceptor_test(stats_test core/stats_test.cc interceptor::core)
interceptor_test(figure_eight_test core/figure_eight_test.cc interceptor::core)
interceptor_test(scenario_test core/scenario_test.cc interceptor::core)
interceptor_test(clock_rng_test core/clock_rng_test.cc interceptor::core)
interceptor_test(polyline_test core/polyline_test.cc interceptor::core)
interceptor_test(file_io_test core/file_io_test.cc interceptor::core)
interceptor_test(frame_stamp_test core/frame_stamp_test.cc interceptor::core)
interceptor_test(collision_cone_test guidance/collision_cone_test.cc interceptor::guidance)
interceptor_test(gripper_design_test guidance/gripper_design_test.cc interceptor::guidance)

interceptor_test(mission_record_test app/mission_record_test.cc app_lib)
interceptor_test(failure_taxonomy_test app/failure_taxonomy_test.cc app_lib)
interceptor_test(campaign_stats_test app/campaign_stats_test.cc app_lib)
# camera_sources_test.cc shares the binary: each app_lib test binary is a long link, twice in make test.
interceptor_test(lockstep_test "app/lockstep_test.cc;app/camera_sources_test.cc" app_lib)
interceptor_test(randomize_test app/randomize_test.cc app_lib)
target_compile_definitions(randomize_test PRIVATE INTERCEPTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The command line as a user meets it: exit codes, messages, --help, --json.
add_test(NAME cli_test COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE:interceptor> -DSRC=${PROJECT_SOURCE_DIR}
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli -P ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_test.cmake)
add_test(NAME cli_render_test COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE:interceptor> -DSRC=${PROJECT_SOURCE_DIR}
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_render -DPART=render -P ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_test.cmake)
set_tests_properties(cli_render_test PROPERTIES LABELS gl)
interceptor_test(world_test sim/world_test.cc interceptor::sim)
interceptor_test(autopilot_test sim/autopilot_test.cc interceptor::sim)
# Rendering through Mesa (dlopen'ed, so its allocations show up unsymbolized to LeakSanitizer and
# cannot be suppressed by module): label gl, run in the plain build, skipped by the sanitizer pass.
set(INTERCEPTOR_TEST_LABEL gl)
interceptor_test(render_test sim/render_test.cc interceptor::sim)
interceptor_test(recording_test integration/recording_test.cc nlohmann_json::nlohmann_json)
unset(INTERCEPTOR_TEST_LABEL)
if(TARGET recording_test)
  target_compile_definitions(recording_test PRIVATE INTERCEPTOR_BIN="$<TARGET_FILE:interceptor>"
                                                    TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(recording_test interceptor)
endif()
interceptor_test(geofence_test guidance/geofence_test.cc interceptor::guidance)
interceptor_test(avoidance_test guidance/avoidance_test.cc interceptor::guidance)
interceptor_test(los_laws_test guidance/los_laws_test.cc interceptor::guidance)
interceptor_test(head_on_test guidance/head_on_test.cc interceptor::guidance)
interceptor_test(sac_test guidance/sac_test.cc interceptor::guidance)
interceptor_test(target_ekf_test estimation/target_ekf_test.cc interceptor::estimation)
interceptor_test(path_fit_test estimation/path_fit_test.cc interceptor::estimation)
interceptor_test(standoff_test estimation/standoff_test.cc interceptor::estimation)
interceptor_test(ball_pass_test estimation/ball_pass_test.cc interceptor::estimation)
interceptor_test(path_phase_test estimation/path_phase_test.cc interceptor::estimation)
interceptor_test(tethered_ball_test estimation/tethered_ball_test.cc interceptor::estimation)
# Whole missions and engagements: run in the plain build; the sanitizer pass skips them (label
# closed_loop) to keep make test inside its time on two cores. Everything they call is covered
# under the sanitizers by the unit tests of each library.
set(INTERCEPTOR_TEST_LABEL closed_loop)
interceptor_test(mission_test integration/mission_test.cc app_lib)
target_compile_definitions(mission_test PRIVATE INTERCEPTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# campaign --resume after a kill -9, and campaign merge's refusals, against the binary itself.
interceptor_test(campaign_resume_test app/campaign_resume_test.cc nlohmann_json::nlohmann_json)
if(TARGET campaign_resume_test)
  target_compile_definitions(campaign_resume_test PRIVATE INTERCEPTOR_BIN="$<TARGET_FILE:interceptor>")
  add_dependencies(campaign_resume_test interceptor)
endif()

interceptor_test(sac_closed_loop_test sim/sac_closed_loop_test.cc interceptor::sim interceptor::guidance)
interceptor_test(engagement_test integration/engagement_test.cc interceptor::mission interceptor::sim)
unset(INTERCEPTOR_TEST_LABEL)
add_test(NAME engagement_50_at_7mps COMMAND engagement_test --gtest_also_run_disabled_tests --gtest_filter=*DISABLED_Fifty*)
set_tests_properties(engagement_50_at_7mps PROPERTIES LABELS long TIMEOUT 3600)
interceptor_test(assignment_test perception/assignment_test.cc interceptor::perception)
interceptor_test(box_tracker_test perception/box_tracker_test.cc interceptor::perception)
interceptor_test(mot_metrics_test perception/mot_metrics_test.cc interceptor::perception)
interceptor_test(color_model_test perception/color_model_test.cc interceptor::perception)
interceptor_test(ball_detector_test perception/ball_detector_test.cc interceptor::perception)
interceptor_test(balloon_detector_test perception/balloon_detector_test.cc interceptor::perception)
interceptor_test(uav_detector_test perception/uav_detector_test.cc interceptor::perception)
interceptor_test(knowledge_test mission/knowledge_test.cc interceptor::mission)
interceptor_test(agent_test mission/agent_test.cc interceptor::mission)
interceptor_test(master_follower_test mission/master_follower_test.cc interceptor::mission)
interceptor_test(manipulator_link_test "devices/manipulator_link_test.cc;devices/manipulator_controller_test.cc" interceptor::devices)
target_include_directories(manipulator_link_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # devices/controller_emulator.h
interceptor_test(camera_calibration_test "devices/camera_calibration_test.cc;devices/video_source_test.cc" interceptor::devices interceptor::sim OpenCV::calib3d OpenCV::imgcodecs OpenCV::imgproc)
interceptor_test(debounced_switch_test mission/debounced_switch_test.cc interceptor::mission)
interceptor_test(task_util_test mission/task_util_test.cc interceptor::mission)
interceptor_test(takeoff_task_test mission/takeoff_task_test.cc interceptor::mission)
interceptor_test(hold_task_test mission/hold_task_test.cc interceptor::mission)
interceptor_test(explore_grab_task_test mission/explore_grab_task_test.cc interceptor::mission)
interceptor_test(track_task_test mission/track_task_test.cc interceptor::mission)
interceptor_test(grab_standby_task_test mission/grab_standby_task_test.cc interceptor::mission)
interceptor_test(grab_task_test mission/grab_task_test.cc interceptor::mission)
interceptor_test(explore_pop_task_test mission/explore_pop_task_test.cc interceptor::mission)
interceptor_test(pop_task_test mission/pop_task_test.cc interceptor::mission)
interceptor_test(land_task_test mission/land_task_test.cc interceptor::mission)
interceptor_test(master_test oms/master_test.cc interceptor::oms)
interceptor_test(dds_bus_test comms/dds_bus_test.cc interceptor::comms_dds interceptor_msgs_c)
interceptor_test(sample_check_test comms/sample_check_test.cc interceptor::comms)
target_compile_definitions(dds_bus_test PRIVATE INTERCEPTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(dds_bus_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # comms/foreign_dds.h
# Distributed mode: five processes of the real binary over DDS on loopback (label distributed;
# the sanitizer pass skips it with the other closed-loop missions).
set(INTERCEPTOR_TEST_LABEL distributed)
interceptor_test(distributed_test integration/distributed_test.cc nlohmann_json::nlohmann_json interceptor_msgs_c)
target_include_directories(distributed_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # comms/foreign_dds.h
unset(INTERCEPTOR_TEST_LABEL)
target_compile_definitions(distributed_test PRIVATE INTERCEPTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  INTERCEPTOR_BIN="$<TARGET_FILE:interceptor>" TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/distributed")
add_dependencies(distributed_test interceptor)

# A campaign on a single-node Slurm started by the test (scripts/slurm/campaign.sbatch): label
# slurm; skipped (exit 77) where Slurm, munge or jq is missing. `make test` installs them.
add_test(NAME slurm_campaign_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_campaign_test.sh
         $<TARGET_FILE:interceptor> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_campaign_test PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 600)
interceptor_test(mavlink_codec_test vehicle/mavlink_codec_test.cc interceptor::vehicle)
# Our MAVLink against node-mavlink (npm, installed by scripts/install-deps.sh --test into tools/oracles).
add_executable(mavlink_vectors vehicle/mavlink_vectors.cc)
target_link_libraries(mavlink_vectors PRIVATE interceptor::vehicle nlohmann_json::nlohmann_json)
interceptor_warnings(mavlink_vectors)
set_target_properties(mavlink_vectors PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME node_mavlink_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vehicle/node_mavlink_test.sh
         $<TARGET_FILE:mavlink_vectors> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/node_mavlink)
set_tests_properties(node_mavlink_test PROPERTIES LABELS oracle TIMEOUT 120)
# MCAP: the writer's layout, and a mission's run.mcap against @mcap/core and @foxglove/schemas
# (npm, installed by scripts/install-deps.sh --test into tools/oracles).
interceptor_test(mcap_writer_test record/mcap_writer_test.cc interceptor::record ZLIB::ZLIB nlohmann_json::nlohmann_json)
interceptor_test(palette_test app/palette_test.cc app_lib)
interceptor_test(replay_test app/replay_test.cc app_lib)
interceptor_test(plot_test app/plot_test.cc app_lib)
interceptor_test(people_text_test app/people_text_test.cc app_lib)
interceptor_test(campaign_report_test app/campaign_report_test.cc app_lib)
add_test(NAME mcap_oracle_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record/mcap_oracle_test.sh
         $<TARGET_FILE:interceptor> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mcap_oracle)
set_tests_properties(mcap_oracle_test PROPERTIES LABELS oracle TIMEOUT 300)
add_test(NAME replay_browser_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/replay_browser_test.sh
         $<TARGET_FILE:interceptor> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/replay_browser)
set_tests_properties(replay_browser_test PROPERTIES LABELS "oracle;browser" TIMEOUT 300)
interceptor_test(mavlink_vehicle_test vehicle/mavlink_vehicle_test.cc interceptor::vehicle)
target_include_directories(mavlink_vehicle_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(mavlink_vehicle_test PRIVATE INTERCEPTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
interceptor_test(emulated_autopilot_test vehicle/emulated_autopilot_test.cc interceptor::vehicle)
interceptor_test(endpoint_test vehicle/endpoint_test.cc interceptor::vehicle)
interceptor_test(px4_dds_test vehicle/px4_dds_test.cc interceptor::vehicle)
interceptor_test(px4_dds_link_test vehicle/px4_dds_link_test.cc interceptor::vehicle)
target_compile_definitions(px4_dds_link_test PRIVATE INTERCEPTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# PX4's DDS topics across vendors: a PX4 stand-in on Fast DDS (Debian's libfastrtps-dev, the
# middleware of PX4's uXRCE-DDS agent), its types generated by fastddsgen from the IDL idlc
# compiles for our backend, reads our set-points and writes the odometry our backend reads. It is
# processes over DDS (label distributed), which the sanitizer build neither builds nor runs.
if(NOT INTERCEPTOR_SANITIZE)
  find_package(fastrtps REQUIRED)
  find_program(FASTDDSGEN fastddsgen REQUIRED)
  set(fastdds_gen ${CMAKE_CURRENT_BINARY_DIR}/fastdds_px4_msgs)
  set(fastdds_idl ${PROJECT_SOURCE_DIR}/src/vehicle/idl/px4_msgs.idl)
  add_custom_command(
    OUTPUT ${fastdds_gen}/px4_msgs.cxx ${fastdds_gen}/px4_msgs.h ${fastdds_gen}/px4_msgsPubSubTypes.cxx
           ${fastdds_gen}/px4_msgsPubSubTypes.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${fastdds_gen}
    COMMAND ${FASTDDSGEN} -replace -d ${fastdds_gen} ${fastdds_idl}
    DEPENDS ${fastdds_idl} VERBATIM)
  # fastddsgen's code, outside our warning flags; the peer itself is ours and under them.
  add_library(fastdds_px4_msgs STATIC ${fastdds_gen}/px4_msgs.cxx ${fastdds_gen}/px4_msgsPubSubTypes.cxx)
  target_include_directories(fastdds_px4_msgs SYSTEM PUBLIC ${fastdds_gen})
  target_link_libraries(fastdds_px4_msgs PUBLIC fastrtps fastcdr)
  add_executable(fastdds_px4_peer vehicle/fastdds_px4_peer.cc)
  target_link_libraries(fastdds_px4_peer PRIVATE fastdds_px4_msgs)
  interceptor_warnings(fastdds_px4_peer)
  set_target_properties(fastdds_px4_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set(INTERCEPTOR_TEST_LABEL distributed)
  interceptor_test(fastdds_interop_test vehicle/fastdds_interop_test.cc interceptor::vehicle
                   nlohmann_json::nlohmann_json)
  unset(INTERCEPTOR_TEST_LABEL)
  add_dependencies(fastdds_interop_test fastdds_px4_peer)
  target_compile_definitions(fastdds_interop_test PRIVATE INTERCEPTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FASTDDS_PX4_PEER="$<TARGET_FILE:fastdds_px4_peer>" TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/vehicle")
endif()
# The hostile scenario files of tests/app/hostile/, a FIFO and /dev/zero, against the binary
# (label closed_loop: it measures the plain binary's CPU time and memory, not a sanitized one's).
set(INTERCEPTOR_TEST_LABEL closed_loop)
interceptor_test(hostile_scenarios_test app/hostile_scenarios_test.cc)
unset(INTERCEPTOR_TEST_LABEL)
target_compile_definitions(hostile_scenarios_test PRIVATE INTERCEPTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  INTERCEPTOR_BIN="$<TARGET_FILE:interceptor>")
add_dependencies(hostile_scenarios_test interceptor)
# The run folder: --out checked at once, a held folder refused, SIGINT writes the summary, the
# report and a checkpoint; --resume finishes (label closed_loop: a real mission, seconds).
add_test(NAME run_folder_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/run_folder_test.sh $<TARGET_FILE:interceptor>
         ${CMAKE_CURRENT_BINARY_DIR}/run_folder)
set_tests_properties(run_folder_test PROPERTIES LABELS closed_loop TIMEOUT 300)
# Every command walked with a table of bad inputs: exit 2 and one line each (label cli: the
# binary started about 70 times, which the ASan build is spared).
add_test(NAME bad_input_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/bad_input_test.sh $<TARGET_FILE:interceptor>
         ${CMAKE_CURRENT_BINARY_DIR}/bad_input)
set_tests_properties(bad_input_test PROPERTIES LABELS cli TIMEOUT 300)
# A run on a disk that fills up (a file-size limit): exit 1 naming the file, the last good
# checkpoint resumable (label closed_loop: four 20 s missions, about 4 s).
add_test(NAME full_disk_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/full_disk_test.sh $<TARGET_FILE:interceptor>
         ${CMAKE_CURRENT_BINARY_DIR}/full_disk)
set_tests_properties(full_disk_test PROPERTIES LABELS closed_loop TIMEOUT 120)
# interceptor vehicle check|hover against interceptor sim --vehicles mavlink-*|px4-dds, on the wall clock
# (label distributed: real processes and ports; about 15 s).
add_test(NAME vehicle_cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/vehicle_cli_test.sh $<TARGET_FILE:interceptor>
         ${CMAKE_CURRENT_BINARY_DIR}/vehicle_cli)
set_tests_properties(vehicle_cli_test PROPERTIES LABELS distributed TIMEOUT 120)
interceptor_test(byte_link_test vehicle/byte_link_test.cc interceptor::vehicle)
target_include_directories(emulated_autopilot_test PRIVATE ${PROJECT_SOURCE_DIR})

# ros2/interceptor_msgs against src/comms/idl/interceptor_msgs.idl: generated from it, and read
# back by ROS 2's rosidl_adapter (label oracle; skipped, 77, where rosidl is missing).
add_executable(idl_to_ros2 ${PROJECT_SOURCE_DIR}/tools/idl_to_ros2/idl_to_ros2.cc)
interceptor_warnings(idl_to_ros2)
set_target_properties(idl_to_ros2 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME ros2_msgs_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2_msgs_test.sh $<TARGET_FILE:idl_to_ros2>
         ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ros2_msgs)
set_tests_properties(ros2_msgs_test PROPERTIES LABELS oracle SKIP_RETURN_CODE 77 TIMEOUT 120)
