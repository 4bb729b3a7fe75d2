# One Google Benchmark program per hot path. `make bench` runs them all.
function(interceptor_bench name source)
  add_executable(${name} ${source})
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
