#include "vehicle/endpoint.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace interceptor::vehicle {
namespace {

TEST(VehicleEndpoint, ParsesEveryScheme) {
  EXPECT_EQ(ParseVehicleEndpoint("sim").kind, EndpointKind::kSim);

  const VehicleEndpoint out = ParseVehicleEndpoint("mavlink:udp://127.0.0.1:14580");
  EXPECT_EQ(out.kind, EndpointKind::kMavlinkUdpOut);
  EXPECT_EQ(out.host, "127.0.0.1");
  EXPECT_EQ(out.port, 14580);
  EXPECT_TRUE(out.IsMavlink());

  const VehicleEndpoint in = ParseVehicleEndpoint("mavlink:udpin://0.0.0.0:14550");
  EXPECT_EQ(in.kind, EndpointKind::kMavlinkUdpIn);
  EXPECT_EQ(in.host, "0.0.0.0");
  EXPECT_EQ(in.port, 14550);

  const VehicleEndpoint serial = ParseVehicleEndpoint("mavlink:serial:/dev/ttyUSB0:921600");
  EXPECT_EQ(serial.kind, EndpointKind::kMavlinkSerial);
  EXPECT_EQ(serial.device, "/dev/ttyUSB0");
  EXPECT_EQ(serial.baud, 921600);

  EXPECT_EQ(ParseVehicleEndpoint("px4:dds").ns, "");
  const VehicleEndpoint dds = ParseVehicleEndpoint("px4:dds:px4_1");
  EXPECT_EQ(dds.kind, EndpointKind::kPx4Dds);
  EXPECT_EQ(dds.ns, "px4_1");
  EXPECT_FALSE(dds.IsMavlink());
}

TEST(VehicleEndpoint, PrintsWhatItParsed) {
  for (const char* url : {"sim", "mavlink:udp://localhost:14580", "mavlink:udpin://0.0.0.0:14540",
                          "mavlink:serial:/dev/ttyACM0:57600", "px4:dds", "px4:dds:px4_2"})
    EXPECT_EQ(ToString(ParseVehicleEndpoint(url)), url);
}

TEST(VehicleEndpoint, RefusesWhatItCannotFly) {
  for (const char* url : {"", "udp://127.0.0.1:14540", "mavlink:udp://127.0.0.1", "mavlink:udp://127.0.0.1:0",
                          "mavlink:udp://:14540x", "mavlink:udpin://0.0.0.0:70000", "mavlink:serial:/dev/ttyUSB0",
                          "mavlink:serial:/dev/ttyUSB0:fast", "px4:dds:", "px4:ddsx", "simulator"})
    EXPECT_THROW(ParseVehicleEndpoint(url), InputError) << url;
}

}  // namespace
}  // namespace interceptor::vehicle
