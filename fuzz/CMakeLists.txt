# libFuzzer needs clang; the rest of the build may use g++. The fuzz target is compiled
# straight from the loader's sources with clang++ (-fsanitize=fuzzer,address,undefined) and
# run for a bounded time by a ctest labelled `fuzz`.
find_program(CLANGXX NAMES clang++-14 clang++)
if(NOT CLANGXX)
  message(STATUS "clang++ not found: the fuzz target is not built")
  return()
endif()

set(FUZZ_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/scenario_fuzz.cc
  ${PROJECT_SOURCE_DIR}/src/core/scenario.cc
  ${PROJECT_SOURCE_DIR}/src/core/figure_eight.cc
  ${PROJECT_SOURCE_DIR}/src/core/frames.cc
  ${PROJECT_SOURCE_DIR}/src/core/error.cc
  ${PROJECT_SOURCE_DIR}/src/core/rng.cc
  ${CMAKE_BINARY_DIR}/src/core/default_scenario.cc)
set(FUZZ_BIN ${CMAKE_BINARY_DIR}/fuzz/scenario_fuzz)
get_target_property(EIGEN_INC Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_custom_command(
  OUTPUT ${FUZZ_BIN}
  COMMAND ${CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -I${PROJECT_SOURCE_DIR}/src -isystem ${EIGEN_INC} ${FUZZ_SOURCES} -lyaml-cpp -o ${FUZZ_BIN}
  DEPENDS ${FUZZ_SOURCES} ${PROJECT_SOURCE_DIR}/src/core/scenario.h
  COMMENT "Building the scenario fuzzer with clang")
add_custom_target(scenario_fuzz ALL DEPENDS ${FUZZ_BIN})
add_dependencies(scenario_fuzz core)  # core generates default_scenario.cc

set(FUZZ_SECONDS 15 CACHE STRING "How long the fuzz ctest runs (make test; longer by -DFUZZ_SECONDS=)")
add_test(NAME fuzz_scenario_loader
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
          sh -c "mkdir -p corpus && cp ${PROJECT_SOURCE_DIR}/config/*.yaml corpus/ && ${FUZZ_BIN} -max_total_time=${FUZZ_SECONDS} -timeout=5 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 corpus"
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
set_tests_properties(fuzz_scenario_loader PROPERTIES LABELS fuzz TIMEOUT 300)
