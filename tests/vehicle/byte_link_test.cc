#include "vehicle/byte_link.h"

#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>

#include "core/error.h"

namespace interceptor::vehicle {
namespace {

std::vector<std::uint8_t> Bytes(std::size_t n, std::uint8_t first = 0) {
  std::vector<std::uint8_t> v(n);
  std::iota(v.begin(), v.end(), first);
  return v;
}

TEST(UdpLink, AListenerAnswersWhoeverSpokeAndDropsWhatItSaysBefore) {
  UdpLink listener({"127.0.0.1", 0, "", 0});
  UdpLink caller({"", 0, "127.0.0.1", listener.local_port()});
  listener.Send(Bytes(10));  // no one heard yet
  EXPECT_EQ(listener.bytes_dropped(), 10u);
  EXPECT_EQ(listener.bytes_sent(), 0u);

  caller.Send(Bytes(5, 100));
  std::vector<std::uint8_t> got;
  ASSERT_TRUE(listener.ReceiveUntil(got, 5, 2.0));
  EXPECT_EQ(got, Bytes(5, 100));

  listener.Send(Bytes(7, 50));  // back to the caller's ephemeral port
  got.clear();
  ASSERT_TRUE(caller.ReceiveUntil(got, 7, 2.0));
  EXPECT_EQ(got, Bytes(7, 50));
  EXPECT_EQ(listener.bytes_sent(), 7u);
}

TEST(UdpLink, AnAutopilotsPortSendsToItsPeerUntilAnotherSpeaks) {
  UdpLink first({"127.0.0.1", 0, "", 0});
  UdpLink second({"127.0.0.1", 0, "", 0});
  UdpLink autopilot({"127.0.0.1", 0, "127.0.0.1", first.local_port(), /*follow_sender=*/true});
  autopilot.Send(Bytes(3));
  std::vector<std::uint8_t> got;
  ASSERT_TRUE(first.ReceiveUntil(got, 3, 2.0));
  second.Send(Bytes(1));  // nothing: `second` has heard no one
  UdpLink caller({"", 0, "127.0.0.1", autopilot.local_port()});
  caller.Send(Bytes(2));
  ASSERT_TRUE(autopilot.ReceiveUntil(got, 2, 2.0));
  autopilot.Send(Bytes(4));
  got.clear();
  ASSERT_TRUE(caller.ReceiveUntil(got, 4, 2.0));
  EXPECT_EQ(first.Receive(got, 0.02), 0u);
}

TEST(UdpLink, ALargeSendArrivesWholeInDatagramsAndNothingMoreComes) {
  UdpLink listener({"127.0.0.1", 0, "", 0});
  UdpLink caller({"", 0, "127.0.0.1", listener.local_port()});
  const std::vector<std::uint8_t> big = Bytes(2 * UdpLink::kMaxDatagram + 123);
  caller.Send(big);
  std::vector<std::uint8_t> got;
  ASSERT_TRUE(listener.ReceiveUntil(got, big.size(), 2.0));
  EXPECT_EQ(got, big);
  EXPECT_EQ(listener.Receive(got, 0.01), 0u);
  EXPECT_FALSE(listener.ReceiveUntil(got, big.size() + 1, 0.05));  // a stated count never reached: a time-out
}

TEST(UdpLink, SendingToNoListenerIsNotAnError) {
  int free_port = 0;
  {
    UdpLink probe({"127.0.0.1", 0, "", 0});
    free_port = probe.local_port();
  }
  UdpLink caller({"", 0, "127.0.0.1", free_port});
  for (int i = 0; i < 3; ++i) caller.Send(Bytes(4));  // ICMP port-unreachable must not surface
  std::vector<std::uint8_t> got;
  EXPECT_EQ(caller.Receive(got, 0.05), 0u);
}

TEST(UdpLink, APortInUseIsRefusedWithTheReason) {
  UdpLink first({"127.0.0.1", 0, "", 0});
  try {
    UdpLink second({"127.0.0.1", first.local_port(), "", 0});
    FAIL() << "bound twice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
}

TEST(SerialLink, RefusesAMissingDeviceAndAnOddBaudRate) {
  EXPECT_THROW(SerialLink("/dev/interceptor-no-such-tty", 57600), std::runtime_error);
  EXPECT_THROW(SerialLink("/dev/null", 12345), InputError);
  EXPECT_THROW(SerialLink("/dev/null", 57600), std::runtime_error);  // not a terminal
}

TEST(OpenByteLink, OpensTheTransportTheUrlNames) {
  const auto link = OpenByteLink(ParseVehicleEndpoint("mavlink:udp://127.0.0.1:9"));
  EXPECT_NE(link->Describe().find("udp"), std::string::npos);
  EXPECT_THROW(OpenByteLink(ParseVehicleEndpoint("px4:dds")), InputError);
  EXPECT_THROW(OpenByteLink(ParseVehicleEndpoint("sim")), InputError);
}

}  // namespace
}  // namespace interceptor::vehicle
