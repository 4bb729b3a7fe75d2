cmake_minimum_required(VERSION 3.25)
project(interceptor VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(INTERCEPTOR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(INTERCEPTOR_BUILD_TESTS "Build the test suite" ON)
option(INTERCEPTOR_BUILD_BENCH "Build the benchmarks" ON)
option(INTERCEPTOR_BUILD_FUZZ "Build the libFuzzer targets with clang" ON)

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

# AddressSanitizer and UndefinedBehaviorSanitizer, all of UBSan's default checks but the
# dynamic-type one (vptr): it instruments every member access of a polymorphic object and is a
# third of this build's compile time, while the code has no downcasts for it to check (one
# dynamic_cast, itself checked) and ASan reports the objects used outside their lifetime.
if(INTERCEPTOR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(INTERCEPTOR_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(src/core)
add_subdirectory(src/msgs)
add_subdirectory(src/perception)
add_subdirectory(src/estimation)
add_subdirectory(src/guidance)
add_subdirectory(src/sim)
add_subdirectory(src/comms)
add_subdirectory(src/vehicle)
add_subdirectory(src/devices)
add_subdirectory(src/record)
add_subdirectory(src/mission)
add_subdirectory(src/oms)
add_subdirectory(src/app)

if(INTERCEPTOR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(INTERCEPTOR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(INTERCEPTOR_BUILD_FUZZ AND INTERCEPTOR_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
