// The transports under a MAVLink link: bytes out, bytes in, nothing of MAVLink itself (the
// parser resynchronises on whatever a transport splits or loses).
//
//   UdpLink     one socket; bound (udpin: where the autopilot sends) and/or given a peer (udp: where
//               to send first). Without a peer, or told to follow the sender, it answers whoever
//               sent last, as MAVLink's routers do; what is sent before anyone is heard is dropped (counted). A Send is one
//               datagram (larger ones are split at kMaxDatagram).
//   SerialLink  a tty in raw mode, 8N1, no flow control, at a standard baud rate.
//
// Receive waits up to timeout_s for the first bytes, then takes all that are there. Both throw
// std::runtime_error with the system's reason when the device or address cannot be opened.
// tests/vehicle/byte_link_test.cc (UDP on loopback, serial over a pseudo-terminal).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "vehicle/endpoint.h"

namespace interceptor::vehicle {

class ByteLink {
 public:
  virtual ~ByteLink();
  virtual void Send(std::span<const std::uint8_t> bytes) = 0;
  // Appends what arrived to `out`; returns how many bytes that was.
  virtual std::size_t Receive(std::vector<std::uint8_t>& out, double timeout_s) = 0;
  virtual std::string Describe() const = 0;
  // Receives until bytes_received() reaches `total` (a count the sender stated: a lockstep's
  // delivery); false when timeout_s passed first.
  bool ReceiveUntil(std::vector<std::uint8_t>& out, std::uint64_t total, double timeout_s);

  std::uint64_t bytes_sent() const { return bytes_sent_; }
  std::uint64_t bytes_received() const { return bytes_received_; }
  std::uint64_t bytes_dropped() const { return bytes_dropped_; }  // sent to no one

 protected:
  ByteLink() = default;
  std::uint64_t bytes_sent_ = 0, bytes_received_ = 0, bytes_dropped_ = 0;
};

struct UdpLinkOptions {
  std::string bind_host;  // empty: no bind (an ephemeral port)
  int bind_port = 0;
  std::string peer_host;  // empty: answer whoever sent last
  int peer_port = 0;
  bool follow_sender = false;  // with a peer: once another sends, answer it instead (an autopilot's port)
};

class UdpLink final : public ByteLink {
 public:
  static constexpr std::size_t kMaxDatagram = 65'000;
  explicit UdpLink(const UdpLinkOptions& o);
  ~UdpLink() override;
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;
  void Send(std::span<const std::uint8_t> bytes) override;
  std::size_t Receive(std::vector<std::uint8_t>& out, double timeout_s) override;
  std::string Describe() const override;
  int local_port() const;  // the port bound (the ephemeral one without bind_port)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class SerialLink final : public ByteLink {
 public:
  SerialLink(const std::string& device, int baud);
  ~SerialLink() override;
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;
  void Send(std::span<const std::uint8_t> bytes) override;
  std::size_t Receive(std::vector<std::uint8_t>& out, double timeout_s) override;
  std::string Describe() const override;

 private:
  std::string device_;
  int baud_ = 0;
  int fd_ = -1;
};

// The transport a MAVLink endpoint names (udp, udpin, serial); throws InputError for any other.
std::unique_ptr<ByteLink> OpenByteLink(const VehicleEndpoint& e);

}  // namespace interceptor::vehicle
