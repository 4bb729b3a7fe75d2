#include "vehicle/endpoint.h"

#include <charconv>
#include <string_view>

#include "core/error.h"

namespace interceptor::vehicle {

namespace {

constexpr std::string_view kUdpOut = "mavlink:udp://";
constexpr std::string_view kUdpIn = "mavlink:udpin://";
constexpr std::string_view kSerial = "mavlink:serial:";
constexpr std::string_view kPx4Dds = "px4:dds";

[[noreturn]] void Bad(const std::string& url, const std::string& why) {
  throw InputError("vehicle endpoint " + url + ": " + why +
                   " (sim, mavlink:udp://HOST:PORT, mavlink:udpin://HOST:PORT, mavlink:serial:DEVICE:BAUD, "
                   "px4:dds[:NAMESPACE])");
}

int ParseNumber(std::string_view text, int lo, int hi, const std::string& url, const char* what) {
  int v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi)
    Bad(url, std::string("bad ") + what + " '" + std::string(text) + "'");
  return v;
}

// HOST:PORT after a UDP scheme.
void ParseHostPort(std::string_view rest, const std::string& url, VehicleEndpoint& e) {
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string_view::npos || colon == 0) Bad(url, "expected HOST:PORT");
  e.host = std::string(rest.substr(0, colon));
  e.port = ParseNumber(rest.substr(colon + 1), 1, 65535, url, "port");
}

}  // namespace

bool VehicleEndpoint::IsMavlink() const {
  switch (kind) {
    case EndpointKind::kMavlinkUdpOut:
    case EndpointKind::kMavlinkUdpIn:
    case EndpointKind::kMavlinkSerial: return true;
    case EndpointKind::kSim:
    case EndpointKind::kPx4Dds: return false;
  }
  return false;
}

VehicleEndpoint ParseVehicleEndpoint(const std::string& url) {
  const std::string_view u = url;
  VehicleEndpoint e;
  if (u == "sim") return e;
  if (u.starts_with(kUdpOut)) {
    e.kind = EndpointKind::kMavlinkUdpOut;
    ParseHostPort(u.substr(kUdpOut.size()), url, e);
    return e;
  }
  if (u.starts_with(kUdpIn)) {
    e.kind = EndpointKind::kMavlinkUdpIn;
    ParseHostPort(u.substr(kUdpIn.size()), url, e);
    return e;
  }
  if (u.starts_with(kSerial)) {
    e.kind = EndpointKind::kMavlinkSerial;
    const std::string_view rest = u.substr(kSerial.size());
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string_view::npos || colon == 0) Bad(url, "expected DEVICE:BAUD");
    e.device = std::string(rest.substr(0, colon));
    e.baud = ParseNumber(rest.substr(colon + 1), 50, 4'000'000, url, "baud rate");
    return e;
  }
  if (u.starts_with(kPx4Dds)) {
    e.kind = EndpointKind::kPx4Dds;
    const std::string_view rest = u.substr(kPx4Dds.size());
    if (rest.empty()) return e;
    if (rest.front() != ':' || rest.size() == 1) Bad(url, "expected px4:dds or px4:dds:NAMESPACE");
    e.ns = std::string(rest.substr(1));
    return e;
  }
  Bad(url, "unknown scheme");
}

std::string ToString(const VehicleEndpoint& e) {
  switch (e.kind) {
    case EndpointKind::kSim: return "sim";
    case EndpointKind::kMavlinkUdpOut: return std::string(kUdpOut) + e.host + ":" + std::to_string(e.port);
    case EndpointKind::kMavlinkUdpIn: return std::string(kUdpIn) + e.host + ":" + std::to_string(e.port);
    case EndpointKind::kMavlinkSerial: return std::string(kSerial) + e.device + ":" + std::to_string(e.baud);
    case EndpointKind::kPx4Dds: return std::string(kPx4Dds) + (e.ns.empty() ? "" : ":" + e.ns);
  }
  return "?";
}

}  // namespace interceptor::vehicle
