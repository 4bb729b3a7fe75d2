// The arm and gripper controller's side of the manipulator's serial line, written from the
// protocol's table in the README apart from devices/ (as hardware/manipulator/manipulator.ino
// is), for the tests that play the controller over a pseudo-terminal.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <string>

namespace interceptor::devices::testing {

// The controller's side: answers the hello, moves the arm 10 % a tick toward its set-point,
// reports its state at 20 Hz and beats at 5 Hz, and retracts (and disarms) after 1 s without the
// companion's heartbeat.
class ControllerEmulator {
 public:
  ControllerEmulator(int fd, int version) : fd_(fd), version_(version) {}
  void Step(double now) {
    char buf[256];
    for (ssize_t n; (n = read(fd_, buf, sizeof buf)) > 0;)
      for (ssize_t i = 0; i < n; ++i) {
        if (buf[i] == '\n') {
          Line(line_, now);
          line_.clear();
        } else if (buf[i] != '\r') {
          line_ += buf[i];
        }
      }
    if (now - heard_ > 1.0 && hello_) arm_setpoint_ = 0, needles_ = false, retracted_on_silence_ = true;
    arm_ += arm_ < arm_setpoint_ ? 10 : arm_ > arm_setpoint_ ? -10 : 0;
    if (!silent_ && hello_ && now - state_sent_ >= 0.05) {
      state_sent_ = now;
      Send("STATE," + std::to_string(arm_) + "," + (a_ ? "1" : "0") + "," + (b_ ? "1" : "0") + "," +
           (needles_ ? "1" : "0"));
    }
    if (!silent_ && hello_ && now - beat_sent_ >= 0.2) beat_sent_ = now, Send("HB," + std::to_string(beats_++));
  }
  void Send(const std::string& body) {
    unsigned x = 0;
    for (const char c : body) x ^= static_cast<unsigned char>(c);
    char tail[8];
    std::snprintf(tail, sizeof tail, "*%02X\r\n", x);
    Raw("$" + body + tail);
  }
  void Raw(const std::string& s) { written_ok_ &= write(fd_, s.data(), s.size()) == static_cast<ssize_t>(s.size()); }
  bool a_ = false, b_ = false, silent_ = false;
  int arm_ = 0, arm_setpoint_ = 0;
  bool needles_ = false, retracted_on_silence_ = false;
  int garbled_ = 0;
  bool written_ok_ = true;
  bool needles_ever_ = false;  // NEEDLES,1 heard at least once
  int hellos_ = 0, heartbeats_ = 0;

 private:
  void Line(const std::string& line, double now) {
    const auto star = line.rfind('*');
    unsigned x = 0, given = 0;
    if (line.empty() || line[0] != '$' || star == std::string::npos ||
        std::sscanf(line.c_str() + star + 1, "%2X", &given) != 1) {
      ++garbled_;
      return;
    }
    for (std::size_t i = 1; i < star; ++i) x ^= static_cast<unsigned char>(line[i]);
    if (x != given) {
      ++garbled_;
      return;
    }
    const std::string body = line.substr(1, star - 1);
    heard_ = now;
    if (body.rfind("HELLO,", 0) == 0) {
      hello_ = true;
      ++hellos_;
      Send("HELLO," + std::to_string(version_) + ",emulator-0.1");
    } else if (body == "ARM,1" || body == "ARM,0") {
      arm_setpoint_ = body == "ARM,1" ? 100 : 0;
      retracted_on_silence_ = false;
    } else if (body == "NEEDLES,1" || body == "NEEDLES,0") {
      needles_ = body == "NEEDLES,1";
      needles_ever_ |= needles_;
    } else if (body.rfind("HB,", 0) == 0) {
      ++heartbeats_;
    }
  }
  int fd_, version_;
  std::string line_;
  bool hello_ = false;
  double heard_ = 0, state_sent_ = -1, beat_sent_ = -1;
  int beats_ = 0;
};

}  // namespace interceptor::devices::testing
