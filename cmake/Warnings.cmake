# Warnings are errors in our code. Third-party headers come in as SYSTEM includes so that
# their warnings (OpenCV under C++20, for one) do not fail our build.
function(interceptor_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Werror)
  if(INTERCEPTOR_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's flow analysis reports false maybe-uninitialized warnings inside libstdc++'s
    # <regex> and <functional> once ASan instruments them; the plain build keeps the warning.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()

# Libraries compile as unity builds, a few sources to a translation unit: the header-heavy
# dependencies (CLI11, nlohmann-json, Eigen, OpenCV) are then parsed and their inline code
# instantiated once a batch instead of once a file, which is most of the build's time on two cores
# (a precompiled header saves little: the cost is instantiation, not parsing).
# -DCMAKE_UNITY_BUILD=OFF on the command line builds file by file (what an IDE wants).
function(interceptor_unity target)
  if(NOT DEFINED CMAKE_UNITY_BUILD OR CMAKE_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

# interceptor_library(NAME SOURCES... [DEPS ...]) : one library target per folder of src/.
function(interceptor_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  interceptor_unity(${name})
  add_library(interceptor::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  interceptor_warnings(${name})
endfunction()

# interceptor_test(NAME SOURCE DEPS...) : one gtest program per unit, discovered by ctest.
# Set INTERCEPTOR_TEST_LABEL before the call to label its tests (e.g. closed_loop).
# The sanitizer build does not run the labels in INTERCEPTOR_SANITIZER_SKIPS (whole missions,
# rendering, processes over DDS: see the Makefile's test-asan), so it does not build them either.
set(INTERCEPTOR_SANITIZER_SKIPS closed_loop gl distributed)
function(interceptor_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  interceptor_warnings(${name})
  # A test's own code is assertions and set-up; the work it checks is in the libraries, built as
  # the build type says. -O1 compiles a test file in about 0.75 of -O3's time.
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${name} PRIVATE -O1)
  endif()
  # Under the sanitizers the test files carry no debug information (a fifth of their compile
  # time): a report's frames in the libraries keep their files and lines, a test's frames their
  # function names (and gtest names the test).
  if(INTERCEPTOR_SANITIZE)
    target_compile_options(${name} PRIVATE -g0)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set(labels unit)
  if(INTERCEPTOR_TEST_LABEL)
    set(labels ${INTERCEPTOR_TEST_LABEL})
  endif()
  if(INTERCEPTOR_SANITIZE AND labels IN_LIST INTERCEPTOR_SANITIZER_SKIPS)
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    return()
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "INTERCEPTOR_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS ${labels})
endfunction()
