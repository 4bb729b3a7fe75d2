#include "devices/manipulator_controller.h"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace interceptor::devices {

namespace {
constexpr double kStateEvery_s = 0.05;
}  // namespace

ManipulatorController::ManipulatorController(int fd, std::string firmware) : fd_(fd), firmware_(std::move(firmware)) {
  const int flags = fcntl(fd_, F_GETFL);
  if (flags >= 0) fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
}

ManipulatorController::~ManipulatorController() {
  if (fd_ >= 0) close(fd_);
  if (device_fd_ >= 0) close(device_fd_);
}

std::unique_ptr<ManipulatorController> ManipulatorController::OnPseudoTerminal(std::string firmware) {
  int controller = -1, device = -1;
  char name[256] = {};
  termios raw{};
  cfmakeraw(&raw);
  if (openpty(&controller, &device, name, &raw, nullptr) != 0)
    throw std::runtime_error(std::string("manipulator emulation: no pseudo-terminal: ") + std::strerror(errno));
  auto c = std::make_unique<ManipulatorController>(controller, std::move(firmware));
  c->device_fd_ = device;
  c->device_ = name;
  return c;
}

void ManipulatorController::Step(double now_s, const ControllerInputs& in) {
  char buf[256];
  std::vector<std::string> bodies;
  for (ssize_t n; (n = read(fd_, buf, sizeof buf)) > 0;)
    parser_.Feed(std::string_view(buf, static_cast<std::size_t>(n)), bodies);
  counts_.rejected = parser_.rejected();
  for (const std::string& b : bodies) OnLine(b, now_s);
  if (!hello_) return;
  if (now_s - heard_s_ > kManipulatorSilence_s && (extend_arm_ || needles_))
    extend_arm_ = false, needles_ = false, ++counts_.silences;
  const std::string state = "STATE," + std::to_string(in.arm_percent) + "," + (in.switch_a ? "1" : "0") + "," +
                            (in.switch_b ? "1" : "0") + "," + (needles_ ? "1" : "0");
  if (state != last_state_ || now_s - state_sent_s_ >= kStateEvery_s) {
    state_sent_s_ = now_s, last_state_ = state;
    Send(state);
  }
  if (now_s - beat_sent_s_ >= kManipulatorHeartbeat_s) {
    beat_sent_s_ = now_s;
    Send("HB," + std::to_string(beats_));
    beats_ = (beats_ + 1) % 65536;
  }
}

void ManipulatorController::OnLine(const std::string& body, double now_s) {
  const std::vector<std::string> f = Fields(body);
  int v = 0;
  bool ok = false;  // nothing but a hello before the handshake
  if (f[0] == "HELLO" && f.size() == 2 && ParseField(f[1], 1, 999, v)) {
    hello_ = ok = true;
    Send("HELLO," + std::to_string(kManipulatorProtocolVersion) + "," + firmware_);
  } else if (hello_ && f.size() == 2) {
    if (f[0] == "HB") {
      ok = ParseField(f[1], 0, 65535, v);
    } else if (f[0] == "ARM" && ParseField(f[1], 0, 1, v)) {
      extend_arm_ = v == 1, ok = true;
    } else if (f[0] == "NEEDLES" && ParseField(f[1], 0, 1, v)) {
      needles_ = v == 1, ok = true;
    }
  }
  if (!ok) {
    ++counts_.unexpected;
    return;
  }
  ++counts_.lines_in;
  heard_s_ = now_s;
}

void ManipulatorController::Send(const std::string& body) {
  const std::string line = EncodeLine(body);
  if (write(fd_, line.data(), line.size()) == static_cast<ssize_t>(line.size())) ++counts_.lines_out;
}

}  // namespace interceptor::devices
