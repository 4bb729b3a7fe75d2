# The command line as a user meets it. Run by ctest: cmake -DBIN=... -DSRC=... -DOUT=... -P cli_test.cmake
file(MAKE_DIRECTORY ${OUT})

function(expect_run expected_rc)
  cmake_parse_arguments(A "" "STDOUT_MATCH;STDERR_MATCH" "ARGS" ${ARGN})
  execute_process(COMMAND ${BIN} ${A_ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 600)  # a hang guard, not a timing check
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "interceptor ${A_ARGS}: exit ${rc}, expected ${expected_rc}\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(A_STDOUT_MATCH AND NOT out MATCHES "${A_STDOUT_MATCH}")
    message(FATAL_ERROR "interceptor ${A_ARGS}: stdout does not match '${A_STDOUT_MATCH}':\n${out}")
  endif()
  if(A_STDERR_MATCH AND NOT err MATCHES "${A_STDERR_MATCH}")
    message(FATAL_ERROR "interceptor ${A_ARGS}: stderr does not match '${A_STDERR_MATCH}':\n${err}")
  endif()
endfunction()

if(PART STREQUAL "render")
# A sparse dataset (a frame each half second) serves the colour model, which wants views, not
# sequences; the evaluation refuses it: its trackers would score their losses, not the detector.
file(REMOVE_RECURSE ${OUT}/sparse)
expect_run(0 ARGS sim --duration 6 --dataset ${OUT}/sparse --dataset-every 0.5 --json STDOUT_MATCH "\"frames_written\": [1-9]")
file(GLOB labels ${OUT}/sparse/frames/*.json)
list(LENGTH labels n_labels)
if(n_labels LESS 3)
  message(FATAL_ERROR "the dataset has ${n_labels} labelled frames")
endif()
expect_run(0 ARGS perception train-color --dataset ${OUT}/sparse --target balloon --out ${OUT}/balloon.yml
           STDOUT_MATCH "trained the balloon colour model")
expect_run(2 ARGS perception eval --dataset ${OUT}/sparse
           STDERR_MATCH "0.500 s apart \\(median\\); the trackers need consecutive camera frames")
# By default at the hand camera's rate: the second after the 4 s settling, 30 frames a vehicle,
# which the evaluation takes.
file(REMOVE_RECURSE ${OUT}/dataset)
expect_run(0 ARGS sim --duration 5 --dataset ${OUT}/dataset --json STDOUT_MATCH "\"frames_written\": [1-9][0-9]+")
expect_run(0 ARGS perception eval --dataset ${OUT}/dataset --balloon-model ${OUT}/balloon.yml --json
           STDOUT_MATCH "\"idf1\"")
expect_run(2 ARGS perception eval --dataset ${OUT}/nowhere STDERR_MATCH "no dataset index")
  return()
endif()

# Bad input, exit 2 with one line, is walked command by command in bad_input_test.sh.
# A vehicle command that hears no autopilot exits 1.
expect_run(1 ARGS vehicle check --vehicle mavlink:udpin://127.0.0.1:31740 --timeout 0.5 STDERR_MATCH "no autopilot")
# An order with no master to hear it says so and exits 1.
expect_run(1 ARGS master --land-all --wait 1 --domain 96 STDERR_MATCH "no master acknowledged")

# Every command has --help.
foreach(cmd "" "config" "config check" "config show" "design" "design gripper" "sim" "perception" "perception eval"
        "perception train-color" "run" "campaign" "agent" "master" "vehicle check" "vehicle hover" "export"
        "export mcap")
  separate_arguments(words UNIX_COMMAND "${cmd}")
  expect_run(0 ARGS ${words} --help STDOUT_MATCH "Usage")
endforeach()

# --version names the release and the commit.
expect_run(0 ARGS --version STDOUT_MATCH "^interceptor [0-9]+\\.[0-9]+\\.[0-9]+ \\(")

# config check: the shipped scenarios pass; a bad one exits 2 naming FILE:LINE:COL: key.
file(GLOB scenarios ${SRC}/config/*.yaml ${SRC}/config/scenarios/*.yaml)
foreach(s ${scenarios})
  expect_run(0 ARGS config check ${s} STDOUT_MATCH ": ok")
endforeach()
file(WRITE ${OUT}/bad.yaml "name: x\narena: {size_m: [100, 60, 20], yaw_deg: 3}\nuavs: []\n")
expect_run(2 ARGS config check ${OUT}/bad.yaml
           STDERR_MATCH "bad.yaml:2:[0-9]+: arena.yaw_deg: unknown key 'yaw_deg'; did you mean 'yaw_from_north_deg'")

# config show prints a scenario that config check accepts.
execute_process(COMMAND ${BIN} config show OUTPUT_FILE ${OUT}/shown.yaml RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "config show failed")
endif()
expect_run(0 ARGS config check ${OUT}/shown.yaml)

# design gripper: the paper's head-on case, as text and as JSON.
expect_run(0 ARGS design gripper --target-speed 8 --interceptor-speed 2 --misalignment-deg 5 --range 0.5
           --engagement head-on STDOUT_MATCH "R_eq: 34.9 mm")
expect_run(0 ARGS design gripper --target-speed 4 --interceptor-speed 6 --misalignment-deg 5 --range 0.5
           --engagement tail-chase --target-radius 0.1 --json
           STDOUT_MATCH "\"gripper_radius_m\": 0.185[0-9]*,.*\"r_eq_m\": 0.085")
expect_run(0 ARGS design gripper --interceptor-speed 2 --misalignment-deg 25 --engagement stationary --json
           STDOUT_MATCH "\"v_r_mps\": -1.81")
file(REMOVE ${OUT}/sweep.png)
expect_run(0 ARGS design gripper --sweep ${OUT}/sweep.png)  # no other flag needed
if(NOT EXISTS ${OUT}/sweep.png)
  message(FATAL_ERROR "--sweep wrote no PNG")
endif()

# sim: the world as MJCF, and a short scripted flight with a JSON summary.
expect_run(0 ARGS sim --export-mjcf ${OUT}/world.xml --duration 0 STDOUT_MATCH "wrote")
file(READ ${OUT}/world.xml mjcf)
if(NOT mjcf MATCHES "<mujoco model=\"challenge1\">" OR NOT mjcf MATCHES "name=\"magnet\"")
  message(FATAL_ERROR "exported MJCF lacks the model or the magnetic link")
endif()
expect_run(0 ARGS sim --duration 3 --script hover --json STDOUT_MATCH "\"real_time_factor\"")

