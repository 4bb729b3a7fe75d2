# Every dependency is a Debian 12 package installed by scripts/install-deps.sh.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# RapidJSON (header only, Debian's rapidjson-dev): the MCAP log's messages, written without a tree.
find_package(RapidJSON REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
# MCAP's chunk compression and CRC32 (src/record).
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED)
if(INTERCEPTOR_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(INTERCEPTOR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# OpenCV: Debian splits it into per-module -dev packages; only the meta package libopencv-dev
# (which drags in every module, viz and contrib included) ships OpenCVConfig.cmake. We install
# the modules we use and make imported targets for them here.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs video videoio ml dnn calib3d)
  find_library(OPENCV_${module}_LIBRARY NAMES opencv_${module} REQUIRED)
  add_library(OpenCV::${module} SHARED IMPORTED)
  set_target_properties(OpenCV::${module} PROPERTIES IMPORTED_LOCATION ${OPENCV_${module}_LIBRARY}
                        INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR}
                        INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
endforeach()
find_package(mujoco REQUIRED)
find_package(Qhull REQUIRED)
find_package(CycloneDDS REQUIRED)
# kainjow's mustache (header only, Debian's libkainjow-mustache-dev): report.html's template.
find_path(KAINJOW_MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp REQUIRED)
