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
file(REMOVE_RECURSE ${OUT}/dataset)
expect_run(0 ARGS sim --duration 5 --dataset ${OUT}/dataset --dataset-every 0.5 --json STDOUT_MATCH "\"frames_written\": [1-9]")
file(GLOB labels ${OUT}/dataset/frames/*.json)
list(LENGTH labels n_labels)
if(n_labels LESS 3)
  message(FATAL_ERROR "the dataset has ${n_labels} labelled frames")
endif()
# The perception tools on it: the colour model trains, the evaluation reports its figures.
expect_run(0 ARGS perception train-color --dataset ${OUT}/dataset --target balloon --out ${OUT}/balloon.yml
           STDOUT_MATCH "trained the balloon colour model")
expect_run(0 ARGS perception eval --dataset ${OUT}/dataset --balloon-model ${OUT}/balloon.yml --json
           STDOUT_MATCH "\"idf1\"")
expect_run(2 ARGS perception eval --dataset ${OUT}/nowhere STDERR_MATCH "no dataset index")
  return()
endif()

# A link the runner does not know exits 2 and names the choices.
expect_run(2 ARGS run --vehicles mavlink-betaflight --out ${OUT}/badlink STDERR_MATCH "native, mavlink-px4 or mavlink-ardupilot")
expect_run(2 ARGS sim --serve --vehicles mavlink-betaflight --wait 1 --out ${OUT}/badserve STDERR_MATCH "mavlink-ardupilot")
# A vehicle command without a MAVLink endpoint exits 2; one that hears no autopilot exits 1.
expect_run(2 ARGS vehicle check --vehicle sim STDERR_MATCH "must be a MAVLink endpoint")
expect_run(1 ARGS vehicle check --vehicle mavlink:udpin://127.0.0.1:31740 --timeout 0.5 STDERR_MATCH "no autopilot")
# Options are never silently ignored or wrapped: each bad value exits 2 naming what is wrong.
foreach(bad -5 0 nan inf 1e9 abc)
  expect_run(2 ARGS run --duration ${bad} --out ${OUT}/baddur STDERR_MATCH "duration")
endforeach()
expect_run(2 ARGS run --seed -1 --out ${OUT}/badseed STDERR_MATCH "seed")
expect_run(2 ARGS run --seed 9007199254740993 --out ${OUT}/badseed STDERR_MATCH "seed")
expect_run(2 ARGS campaign --seed -5 --runs 1 --out ${OUT}/badcseed STDERR_MATCH "seed")
expect_run(2 ARGS campaign --duration nan --runs 1 --out ${OUT}/badcdur STDERR_MATCH "duration")
expect_run(2 ARGS agent --uav uav1 --duration 0 STDERR_MATCH "duration")
expect_run(2 ARGS --log-level bogus config show STDERR_MATCH "log-level")
# The loader reads a regular file of at most 1 MiB, one YAML document: a directory, a device, a
# FIFO (which would block) and a second document are refused at once.
expect_run(2 ARGS config check ${OUT} STDERR_MATCH "a directory, not a scenario file")
expect_run(2 ARGS config check /dev/zero STDERR_MATCH "not a regular file")
execute_process(COMMAND mkfifo ${OUT}/scenario.fifo)
expect_run(2 ARGS config check ${OUT}/scenario.fifo STDERR_MATCH "not a regular file")
file(REMOVE ${OUT}/scenario.fifo)
file(READ ${SRC}/config/challenge1.yaml one_document)
file(WRITE ${OUT}/two_documents.yaml "${one_document}\n---\nname: another\n")
expect_run(2 ARGS config check ${OUT}/two_documents.yaml STDERR_MATCH "a second YAML document")
# An order with no master to hear it says so and exits 1.
expect_run(1 ARGS master --land-all --wait 1 --domain 96 STDERR_MATCH "no master acknowledged")
# A vehicle URL the agent cannot fly exits 2 before it joins anything, naming the forms it takes.
expect_run(2 ARGS agent --uav uav1 --vehicle udp://127.0.0.1:14540 STDERR_MATCH "mavlink:udpin://HOST:PORT")
expect_run(2 ARGS agent --uav uav1 --vehicle px4:dds:px4_1 --domain 97 STDERR_MATCH "PX4's DDS topics are not flown")

# Every command has --help.
foreach(cmd "" "config" "config check" "config show" "design" "design gripper" "sim" "perception" "perception eval"
        "perception train-color" "run" "campaign" "agent" "master" "vehicle check" "vehicle hover")
  separate_arguments(words UNIX_COMMAND "${cmd}")
  expect_run(0 ARGS ${words} --help STDOUT_MATCH "Usage")
endforeach()

# config check: the shipped scenarios pass; a bad one exits 2 naming FILE:LINE:COL: key.
file(GLOB scenarios ${SRC}/config/*.yaml ${SRC}/config/scenarios/*.yaml)
foreach(s ${scenarios})
  expect_run(0 ARGS config check ${s} STDOUT_MATCH ": ok")
endforeach()
file(WRITE ${OUT}/bad.yaml "name: x\narena: {size_m: [100, 60, 20], yaw_deg: 3}\nuavs: []\n")
expect_run(2 ARGS config check ${OUT}/bad.yaml
           STDERR_MATCH "bad.yaml:2:[0-9]+: arena.yaw_deg: unknown key 'yaw_deg'; did you mean 'yaw_from_north_deg'")
expect_run(2 ARGS config check ${OUT}/does-not-exist.yaml STDERR_MATCH "cannot open")
expect_run(2 ARGS config frobnicate)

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
expect_run(2 ARGS design gripper --target-speed 4 --interceptor-speed 6 --engagement sideways)
expect_run(2 ARGS design gripper --interceptor-speed 2 --engagement head-on STDERR_MATCH "target-speed")
file(REMOVE ${OUT}/sweep.png)
expect_run(0 ARGS design gripper --interceptor-speed 2 --sweep ${OUT}/sweep.png)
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
expect_run(2 ARGS sim --scenario ${OUT}/bad.yaml --duration 1 STDERR_MATCH "bad.yaml:2")
