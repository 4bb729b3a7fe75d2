# libFuzzer needs clang; the rest of the build may use g++. Each fuzz target is compiled
# straight from its sources with clang++ (-fsanitize=fuzzer,address,undefined) and run for a
# bounded time by a ctest labelled `fuzz`: the scenario loader, the samples off the network, and
# the MAVLink parser.
find_program(CLANGXX NAMES clang++-14 clang++)
if(NOT CLANGXX)
  message(STATUS "clang++ not found: the fuzz targets are not built")
  return()
endif()

get_target_property(EIGEN_INC Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(FUZZ_SECONDS 10 CACHE STRING "How long each fuzz ctest runs (make test; longer by -DFUZZ_SECONDS=)")

# interceptor_fuzz_target(NAME SOURCES ... HEADERS ... INCLUDES ... LIBS ... AFTER target)
# builds fuzz/NAME from the sources with clang.
function(interceptor_fuzz_target name)
  cmake_parse_arguments(F "" "AFTER" "SOURCES;HEADERS;INCLUDES;LIBS" ${ARGN})
  set(bin ${CMAKE_BINARY_DIR}/fuzz/${name})
  list(TRANSFORM F_INCLUDES PREPEND -I)
  add_custom_command(
    OUTPUT ${bin}
    COMMAND ${CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
            -I${PROJECT_SOURCE_DIR}/src ${F_INCLUDES} -isystem ${EIGEN_INC} ${F_SOURCES} ${F_LIBS} -o ${bin}
    DEPENDS ${F_SOURCES} ${F_HEADERS}
    COMMENT "Building the fuzz target ${name} with clang")
  add_custom_target(${name} ALL DEPENDS ${bin})
  add_dependencies(${name} ${F_AFTER})
endfunction()

# The scenario loader: any input loads or throws InputError.
interceptor_fuzz_target(scenario_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scenario_fuzz.cc ${PROJECT_SOURCE_DIR}/src/core/scenario.cc
          ${PROJECT_SOURCE_DIR}/src/core/figure_eight.cc ${PROJECT_SOURCE_DIR}/src/core/frames.cc
          ${PROJECT_SOURCE_DIR}/src/core/error.cc ${PROJECT_SOURCE_DIR}/src/core/rng.cc
          ${CMAKE_BINARY_DIR}/src/core/default_scenario.cc
  HEADERS ${PROJECT_SOURCE_DIR}/src/core/scenario.h
  LIBS -lyaml-cpp
  AFTER core)  # core generates default_scenario.cc
add_test(NAME fuzz_scenario_loader
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
          sh -c "mkdir -p corpus && cp ${PROJECT_SOURCE_DIR}/config/*.yaml corpus/ && ./scenario_fuzz -max_total_time=${FUZZ_SECONDS} -timeout=5 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 corpus"
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
set_tests_properties(fuzz_scenario_loader PROPERTIES LABELS fuzz TIMEOUT 300)

# The samples off the network: the DDS types' conversions and checks, and the autopilot behind
# them (the IDL's generated header only: the types, none of Cyclone's code runs).
interceptor_fuzz_target(sample_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sample_fuzz.cc ${PROJECT_SOURCE_DIR}/src/comms/sample_check.cc
          ${PROJECT_SOURCE_DIR}/src/msgs/vocabulary.cc ${PROJECT_SOURCE_DIR}/src/sim/autopilot.cc
          ${PROJECT_SOURCE_DIR}/src/core/frames.cc ${PROJECT_SOURCE_DIR}/src/core/figure_eight.cc
          ${PROJECT_SOURCE_DIR}/src/core/error.cc
  HEADERS ${PROJECT_SOURCE_DIR}/src/comms/dds_convert.h ${PROJECT_SOURCE_DIR}/src/comms/sample_check.h
          ${PROJECT_SOURCE_DIR}/src/sim/autopilot.h
  INCLUDES ${CMAKE_BINARY_DIR}/src/comms
  LIBS -lddsc
  AFTER interceptor_msgs_c)  # the IDL's generated header
add_test(NAME fuzz_network_samples
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
          sh -c "mkdir -p sample_corpus && ./sample_fuzz -max_total_time=${FUZZ_SECONDS} -timeout=5 -rss_limit_mb=2048 -max_len=512 -print_final_stats=1 sample_corpus"
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
set_tests_properties(fuzz_network_samples PROPERTIES LABELS fuzz TIMEOUT 300)

# The MAVLink 2 parser: framed, signed and corrupted streams, whole and in pieces.
interceptor_fuzz_target(mavlink_fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mavlink_fuzz.cc ${PROJECT_SOURCE_DIR}/src/vehicle/mavlink_frame.cc
          ${PROJECT_SOURCE_DIR}/src/vehicle/mavlink_messages.cc ${PROJECT_SOURCE_DIR}/src/core/error.cc
  HEADERS ${PROJECT_SOURCE_DIR}/src/vehicle/mavlink_frame.h ${PROJECT_SOURCE_DIR}/src/vehicle/mavlink_messages.h
          ${PROJECT_SOURCE_DIR}/src/vehicle/mavlink_codec.h
  LIBS -lcrypto
  AFTER vehicle)
add_test(NAME fuzz_mavlink_parser
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
          sh -c "mkdir -p mavlink_corpus && ./mavlink_fuzz -max_total_time=${FUZZ_SECONDS} -timeout=5 -rss_limit_mb=2048 -max_len=1024 -print_final_stats=1 mavlink_corpus"
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
set_tests_properties(fuzz_mavlink_parser PROPERTIES LABELS fuzz TIMEOUT 300)
