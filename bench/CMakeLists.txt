# One Google Benchmark program per hot path. `make bench` builds (target `benchmarks`) and runs
# them all; the default build leaves them out, so that `make test` stays inside CI's time.
add_custom_target(benchmarks)
function(interceptor_bench name source)
  add_executable(${name} EXCLUDE_FROM_ALL ${source})
  add_dependencies(benchmarks ${name})
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark benchmark::benchmark_main)
  interceptor_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

interceptor_bench(core_bench core_bench.cc interceptor::core)
interceptor_bench(guidance_bench guidance_bench.cc interceptor::guidance interceptor::estimation)
interceptor_bench(sim_bench sim_bench.cc interceptor::sim)
interceptor_bench(perception_bench perception_bench.cc interceptor::perception)
target_include_directories(perception_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/perception)
interceptor_bench(mission_bench mission_bench.cc app_lib)
interceptor_bench(vehicle_bench vehicle_bench.cc interceptor::vehicle)
target_include_directories(vehicle_bench PRIVATE ${PROJECT_SOURCE_DIR})
