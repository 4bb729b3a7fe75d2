#include "devices/manipulator_link.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>

#include "core/error.h"

namespace interceptor::devices {

namespace {
constexpr double kHelloEvery_s = 0.5;
constexpr double kSetpointsEvery_s = 1.0;  // sent again though unchanged: a controller reset hears them
constexpr int kArmOutPercent = 95;

speed_t BaudConstant(int baud) {
  static const std::map<int, speed_t> kBauds = {{9600, B9600},   {19200, B19200},   {38400, B38400},
                                                {57600, B57600}, {115200, B115200}, {230400, B230400}};
  const auto it = kBauds.find(baud);
  if (it == kBauds.end())
    throw InputError("--manipulator: baud " + std::to_string(baud) +
                     " is none of 9600 19200 38400 57600 115200 230400");
  return it->second;
}

}  // namespace

const char* ToString(ManipulatorStatus s) {
  switch (s) {
    case ManipulatorStatus::kConnecting: return "connecting";
    case ManipulatorStatus::kReady: return "ready";
    case ManipulatorStatus::kVersionMismatch: return "version_mismatch";
    case ManipulatorStatus::kDead: return "dead";
  }
  return "?";
}

ManipulatorLink::ManipulatorLink(int fd) : fd_(fd) {
  const int flags = fcntl(fd_, F_GETFL);
  if (flags >= 0) fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
}

ManipulatorLink::~ManipulatorLink() {
  if (fd_ >= 0) close(fd_);
}

std::unique_ptr<ManipulatorLink> ManipulatorLink::OpenSerial(const std::string& device, int baud) {
  const speed_t speed = BaudConstant(baud);
  const int fd = open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) throw InputError("--manipulator: " + device + ": " + std::strerror(errno));
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    close(fd);
    throw InputError("--manipulator: " + device + " is not a serial line");
  }
  cfmakeraw(&tio);
  cfsetispeed(&tio, speed);
  cfsetospeed(&tio, speed);
  tio.c_cflag |= CLOCAL | CREAD;
  tcsetattr(fd, TCSANOW, &tio);
  return std::make_unique<ManipulatorLink>(fd);
}

std::pair<std::string, int> ManipulatorLink::ParseEndpoint(const std::string& spec) {
  const std::string prefix = "serial:";
  const auto colon = spec.rfind(':');
  int baud = 0;
  if (spec.rfind(prefix, 0) != 0 || colon <= prefix.size() || !ParseField(spec.substr(colon + 1), 1, 4000000, baud))
    throw InputError("--manipulator " + spec + ": give serial:DEVICE:BAUD, e.g. serial:/dev/ttyACM0:115200");
  BaudConstant(baud);
  return {spec.substr(prefix.size(), colon - prefix.size()), baud};
}

ManipulatorStatus ManipulatorLink::status(double now_s) const {
  if (controller_version_ != 0 && controller_version_ != kManipulatorProtocolVersion)
    return ManipulatorStatus::kVersionMismatch;
  if (controller_version_ == 0) return ManipulatorStatus::kConnecting;
  return now_s - heard_s_ < kManipulatorSilence_s ? ManipulatorStatus::kReady : ManipulatorStatus::kDead;
}

bool ManipulatorLink::limit_switch(double now_s) const { return alive(now_s) && (state_.switch_a || state_.switch_b); }

bool ManipulatorLink::arm_extended(double now_s) const { return alive(now_s) && state_.arm_percent >= kArmOutPercent; }

void ManipulatorLink::Step(double now_s, bool extend_arm, bool arm_needles) {
  Read(now_s);
  SendDue(now_s, extend_arm, arm_needles);
}

void ManipulatorLink::Read(double now_s) {
  char buf[256];
  std::vector<std::string> bodies;
  for (;;) {
    const ssize_t n = read(fd_, buf, sizeof buf);
    if (n <= 0) break;
    parser_.Feed(std::string_view(buf, static_cast<std::size_t>(n)), bodies);
  }
  counts_.rejected = parser_.rejected();
  for (const std::string& b : bodies) OnLine(b, now_s);
}

void ManipulatorLink::OnLine(const std::string& body, double now_s) {
  const std::vector<std::string> f = Fields(body);
  int a = 0, b = 0, c = 0, d = 0;
  bool ok = false;
  if (f[0] == "HELLO" && f.size() >= 2 && ParseField(f[1], 1, 999, a)) {
    controller_version_ = a;
    firmware_ = f.size() >= 3 ? f[2] : "";
    ok = true;
  } else if (f[0] == "HB" && f.size() == 2 && ParseField(f[1], 0, 65535, a)) {
    ok = controller_version_ != 0;
  } else if (f[0] == "STATE" && f.size() == 5 && ParseField(f[1], 0, 100, a) && ParseField(f[2], 0, 1, b) &&
             ParseField(f[3], 0, 1, c) && ParseField(f[4], 0, 1, d)) {
    state_ = {a, b == 1, c == 1, d == 1};
    ok = controller_version_ != 0;
  }
  if (!ok) {
    ++counts_.unexpected;
    return;
  }
  ++counts_.lines_in;
  heard_s_ = now_s;
}

void ManipulatorLink::Send(const std::string& body) {
  const std::string line = EncodeLine(body);
  if (write(fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
    ++counts_.write_drops;
    return;
  }
  ++counts_.lines_out;
}

void ManipulatorLink::SendDue(double now_s, bool extend_arm, bool arm_needles) {
  if (controller_version_ == 0) {
    if (now_s - hello_sent_s_ >= kHelloEvery_s) {
      hello_sent_s_ = now_s;
      Send("HELLO," + std::to_string(kManipulatorProtocolVersion));
    }
    return;
  }
  if (status(now_s) == ManipulatorStatus::kVersionMismatch) return;  // no commands to a stranger
  if (now_s - heartbeat_sent_s_ >= kManipulatorHeartbeat_s) {
    heartbeat_sent_s_ = now_s;
    Send("HB," + std::to_string(heartbeat_));
    heartbeat_ = (heartbeat_ + 1) % 65536;
  }
  const bool due = now_s - setpoints_sent_s_ >= kSetpointsEvery_s;
  if (due || sent_arm_ != static_cast<int>(extend_arm)) {
    sent_arm_ = extend_arm;
    Send(std::string("ARM,") + (extend_arm ? "1" : "0"));
  }
  if (due || sent_needles_ != static_cast<int>(arm_needles)) {
    sent_needles_ = arm_needles;
    Send(std::string("NEEDLES,") + (arm_needles ? "1" : "0"));
  }
  if (due) setpoints_sent_s_ = now_s;
}

}  // namespace interceptor::devices
