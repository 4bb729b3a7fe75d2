# The edge layer to real vehicles: MAVLink 2 (and the autopilot side the simulator serves). It
# knows core only; only app wires it to the autonomy and to the simulator.
find_package(OpenSSL REQUIRED)
interceptor_library(vehicle
  SOURCES autopilot_modes.cc byte_link.cc emulated_autopilot.cc endpoint.cc mavlink_frame.cc mavlink_messages.cc
    mavlink_vehicle.cc
  PUBLIC_DEPS interceptor::core
  PRIVATE_DEPS OpenSSL::Crypto)
