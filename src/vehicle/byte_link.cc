#include "vehicle/byte_link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "core/error.h"

namespace interceptor::vehicle {

namespace {

[[noreturn]] void SystemError(const std::string& what) { throw std::runtime_error(what + ": " + std::strerror(errno)); }

sockaddr_in Resolve(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res); rc != 0 || !res)
    throw std::runtime_error("udp: cannot resolve " + host + ": " + gai_strerror(rc));
  sockaddr_in a{};
  std::memcpy(&a, res->ai_addr, sizeof a);
  freeaddrinfo(res);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  return a;
}

std::string ToString(const sockaddr_in& a) {
  std::array<char, INET_ADDRSTRLEN> buf{};
  inet_ntop(AF_INET, &a.sin_addr, buf.data(), buf.size());
  return std::string(buf.data()) + ":" + std::to_string(ntohs(a.sin_port));
}

// Waits up to timeout_s for fd to be readable; false on time-out.
bool WaitReadable(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  const int ms = static_cast<int>(std::ceil(std::max(timeout_s, 0.0) * 1000));
  for (;;) {
    const int rc = poll(&p, 1, ms);
    if (rc >= 0) return rc > 0;
    if (errno != EINTR) SystemError("poll");
  }
}

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    default:
      throw InputError("serial: " + std::to_string(baud) +
                       " is not a standard baud rate (9600 ... 3000000, e.g. 57600, 115200, 921600)");
  }
}

}  // namespace

ByteLink::~ByteLink() = default;

bool ByteLink::ReceiveUntil(std::vector<std::uint8_t>& out, std::uint64_t total, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (bytes_received_ < total) {
    const double left = std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    if (left <= 0) return false;
    Receive(out, left);
  }
  return true;
}

struct UdpLink::Impl {
  int fd = -1;
  bool have_peer = false;
  bool fixed_peer = false;
  sockaddr_in peer{};
  int local_port = 0;
  std::vector<std::uint8_t> buf = std::vector<std::uint8_t>(65'536);
};

UdpLink::UdpLink(const UdpLinkOptions& o) : impl_(std::make_unique<Impl>()) {
  Impl& i = *impl_;
  i.fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (i.fd < 0) SystemError("udp: socket");
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr.s_addr = htonl(INADDR_ANY);
  if (!o.bind_host.empty()) local = Resolve(o.bind_host, o.bind_port);
  if (bind(i.fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const std::string where = ToString(local);
    close(i.fd);
    SystemError("udp: bind " + where);
  }
  socklen_t len = sizeof local;
  getsockname(i.fd, reinterpret_cast<sockaddr*>(&local), &len);
  i.local_port = ntohs(local.sin_port);
  if (!o.peer_host.empty()) {
    i.peer = Resolve(o.peer_host, o.peer_port);
    i.have_peer = true;
    i.fixed_peer = !o.follow_sender;
  }
}

UdpLink::~UdpLink() {
  if (impl_->fd >= 0) close(impl_->fd);
}

int UdpLink::local_port() const { return impl_->local_port; }

void UdpLink::Send(std::span<const std::uint8_t> bytes) {
  Impl& i = *impl_;
  if (!i.have_peer) {
    bytes_dropped_ += bytes.size();
    return;
  }
  for (std::size_t at = 0; at < bytes.size(); at += kMaxDatagram) {
    const std::size_t n = std::min(kMaxDatagram, bytes.size() - at);
    // Unconnected: a peer not (yet) listening costs a lost datagram, never an error on the next call.
    const ssize_t sent =
        sendto(i.fd, bytes.data() + at, n, 0, reinterpret_cast<const sockaddr*>(&i.peer), sizeof i.peer);
    if (sent == static_cast<ssize_t>(n))
      bytes_sent_ += n;
    else
      bytes_dropped_ += n;
  }
}

std::size_t UdpLink::Receive(std::vector<std::uint8_t>& out, double timeout_s) {
  Impl& i = *impl_;
  if (!WaitReadable(i.fd, timeout_s)) return 0;
  std::size_t got = 0;
  for (;;) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = recvfrom(i.fd, i.buf.data(), i.buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      if (errno == EINTR || errno == ECONNREFUSED) continue;
      SystemError("udp: recvfrom");
    }
    out.insert(out.end(), i.buf.begin(), i.buf.begin() + n);
    got += static_cast<std::size_t>(n);
    if (!i.fixed_peer) {
      i.peer = from;
      i.have_peer = true;
    }
  }
  bytes_received_ += got;
  return got;
}

std::string UdpLink::Describe() const {
  return "udp :" + std::to_string(impl_->local_port) + (impl_->have_peer ? " -> " + ToString(impl_->peer) : "");
}

SerialLink::SerialLink(const std::string& device, int baud) : device_(device), baud_(baud) {
  const speed_t speed = BaudConstant(baud);
  fd_ = open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) SystemError("serial: open " + device);
  termios t{};
  if (tcgetattr(fd_, &t) != 0) {
    close(fd_);
    SystemError("serial: " + device + " is not a terminal");
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (tcsetattr(fd_, TCSANOW, &t) != 0) {
    close(fd_);
    SystemError("serial: configure " + device);
  }
}

SerialLink::~SerialLink() {
  if (fd_ >= 0) close(fd_);
}

void SerialLink::Send(std::span<const std::uint8_t> bytes) {
  std::size_t at = 0;
  while (at < bytes.size()) {
    const ssize_t n = write(fd_, bytes.data() + at, bytes.size() - at);
    if (n > 0) {
      at += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) SystemError("serial: write " + device_);
    pollfd p{fd_, POLLOUT, 0};
    if (poll(&p, 1, 1000) == 0) break;  // the port does not drain: the rest is lost, as on a cut wire
  }
  bytes_sent_ += at;
  bytes_dropped_ += bytes.size() - at;
}

std::size_t SerialLink::Receive(std::vector<std::uint8_t>& out, double timeout_s) {
  if (!WaitReadable(fd_, timeout_s)) return 0;
  std::array<std::uint8_t, 4096> buf{};
  std::size_t got = 0;
  for (;;) {
    const ssize_t n = read(fd_, buf.data(), buf.size());
    if (n > 0) {
      out.insert(out.end(), buf.begin(), buf.begin() + n);
      got += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EIO) SystemError("serial: read " + device_);
    break;  // nothing more now (EIO: a pseudo-terminal's other end closed)
  }
  bytes_received_ += got;
  return got;
}

std::string SerialLink::Describe() const { return "serial " + device_ + " at " + std::to_string(baud_) + " baud"; }

std::unique_ptr<ByteLink> OpenByteLink(const VehicleEndpoint& e) {
  switch (e.kind) {
    case EndpointKind::kMavlinkUdpIn: return std::make_unique<UdpLink>(UdpLinkOptions{e.host, e.port, "", 0});
    case EndpointKind::kMavlinkUdpOut: return std::make_unique<UdpLink>(UdpLinkOptions{"", 0, e.host, e.port});
    case EndpointKind::kMavlinkSerial: return std::make_unique<SerialLink>(e.device, e.baud);
    case EndpointKind::kSim:
    case EndpointKind::kPx4Dds: break;
  }
  throw InputError("vehicle endpoint " + ToString(e) + " is not a MAVLink transport");
}

}  // namespace interceptor::vehicle
