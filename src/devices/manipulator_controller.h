// The controller's end of the manipulator's serial line (devices/manipulator_protocol.h), as the
// board's firmware (hardware/manipulator/manipulator.ino) runs it, for a simulated airframe: the
// simulator serves each vehicle's arm and basket through one on a pseudo-terminal, so that an
// agent drives them over the line as it would a real board. The arm's motion and the switches
// are its host's (the simulated arm); the controller holds the set-points the companion sends,
// and drops them when the companion falls silent.
//
// The invariants (manipulator_controller_test.cc, against the companion's ManipulatorLink over a
// pseudo-terminal): it answers only a hello, reports only after one, and retracts and disarms
// after kManipulatorSilence_s without the companion's heartbeat.
#pragma once

#include <memory>
#include <string>

#include "devices/manipulator_protocol.h"

namespace interceptor::devices {

// What the host's arm and basket read now.
struct ControllerInputs {
  int arm_percent = 0;  // [%] 0 retracted, 100 extended
  bool switch_a = false, switch_b = false;
};

struct ControllerCounts {
  long lines_in = 0, lines_out = 0, rejected = 0, unexpected = 0;
  long silences = 0;  // times the companion fell silent with the arm asked out or the needles armed
};

class ManipulatorController {
 public:
  ManipulatorController(int fd, std::string firmware);  // owns fd
  ~ManipulatorController();
  ManipulatorController(const ManipulatorController&) = delete;
  ManipulatorController& operator=(const ManipulatorController&) = delete;

  // A controller on a new pseudo-terminal; device() is the path the companion opens (as it
  // opens /dev/ttyACM0). Throws std::runtime_error when the system gives none.
  static std::unique_ptr<ManipulatorController> OnPseudoTerminal(std::string firmware);

  // One tick at now_s: reads the companion's lines, then reports (the hello's answer, HB at
  // 5 Hz, STATE at 20 Hz and on change).
  void Step(double now_s, const ControllerInputs& in);

  bool extend_arm() const { return extend_arm_; }  // the arm's set-point
  bool needles_armed() const { return needles_; }
  bool connected() const { return hello_; }
  const std::string& device() const { return device_; }
  const ControllerCounts& counts() const { return counts_; }

 private:
  void OnLine(const std::string& body, double now_s);
  void Send(const std::string& body);

  int fd_ = -1, device_fd_ = -1;  // the pseudo-terminal's other end, held open for the companion
  std::string firmware_, device_;
  LineParser parser_;
  ControllerCounts counts_;
  bool hello_ = false, extend_arm_ = false, needles_ = false;
  double heard_s_ = -1e300, state_sent_s_ = -1e300, beat_sent_s_ = -1e300;
  int beats_ = 0;
  std::string last_state_;
};

}  // namespace interceptor::devices
