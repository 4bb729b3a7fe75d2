// Where an agent finds its vehicle, as a URL (the agent's --vehicle):
//
//   sim                                   the simulator's own link (distributed mode: the feed's state)
//   mavlink:udpin://0.0.0.0:14540         MAVLink 2 over UDP: listen there; answer whoever sent last
//                                         (PX4 SITL sends its offboard link to 14540 + instance)
//   mavlink:udp://127.0.0.1:14580         MAVLink 2 over UDP: send there first, hear its answers
//   mavlink:serial:/dev/ttyUSB0:921600    MAVLink 2 over a serial port (8N1, raw) at that baud rate
//   px4:dds[:px4_1]                       PX4's DDS topics, in that vehicle namespace
//
// ParseVehicleEndpoint throws InputError naming the URL for anything else; tests/vehicle/endpoint_test.cc.
#pragma once

#include <string>

namespace interceptor::vehicle {

enum class EndpointKind { kSim, kMavlinkUdpOut, kMavlinkUdpIn, kMavlinkSerial, kPx4Dds };

struct VehicleEndpoint {
  EndpointKind kind = EndpointKind::kSim;
  std::string host;    // UDP: the address to send to (out) or bind (in)
  int port = 0;        // UDP
  std::string device;  // serial
  int baud = 0;        // serial
  std::string ns;      // px4:dds: the vehicle's namespace ("" for a single vehicle)
  bool IsMavlink() const;
};

VehicleEndpoint ParseVehicleEndpoint(const std::string& url);
std::string ToString(const VehicleEndpoint& e);  // the URL again, normalised

}  // namespace interceptor::vehicle
