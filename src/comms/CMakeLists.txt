interceptor_library(comms
  SOURCES bus.cc sample_check.cc
  PUBLIC_DEPS interceptor::msgs)

# Distributed mode: the Bus and the simulator link over Cyclone DDS. The IDL types are generated
# by idlc and compiled as C, outside our warning flags; nothing of the autonomy links this.
idlc_generate(TARGET interceptor_msgs_idl FILES idl/interceptor_msgs.idl DEFAULT_EXTENSIBILITY final)
add_library(interceptor_msgs_c STATIC)
target_link_libraries(interceptor_msgs_c PRIVATE interceptor_msgs_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(interceptor_msgs_c SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
interceptor_library(comms_dds
  SOURCES dds_util.cc dds_bus.cc sim_link.cc
  PUBLIC_DEPS interceptor::comms
  PRIVATE_DEPS interceptor_msgs_c CycloneDDS::ddsc)
