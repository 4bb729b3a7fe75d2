# The default colour models (trained by `interceptor perception train-color`, shipped under
# config/models/) are compiled in, so the camera pipeline needs no file on disk.
foreach(target ball balloon)
  set(model_file ${PROJECT_SOURCE_DIR}/config/models/${target}_color.yml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${model_file})
  string(TOUPPER ${target} upper)
  if(EXISTS ${model_file})
    file(READ ${model_file} INTERCEPTOR_${upper}_MODEL)
  else()
    set(INTERCEPTOR_${upper}_MODEL "")
  endif()
endforeach()
configure_file(default_models.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/perception/default_models.h @ONLY)

interceptor_library(perception
  SOURCES assignment.cc ball_detector.cc mot_metrics.cc balloon_detector.cc bgr_lut.cc box_tracker.cc color_model.cc pipeline.cc
          uav_detector.cc
  PUBLIC_DEPS interceptor::core OpenCV::core OpenCV::imgproc OpenCV::video OpenCV::ml OpenCV::dnn)
target_include_directories(perception PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
