// The companion's end of the manipulator's serial line (devices/manipulator_protocol.h): the
// version handshake, the heartbeat both ways, the arm and needle set-points, the controller's
// state. Driven by Step on the caller's monotonic clock; it never blocks.
//
// The invariants (manipulator_link_test.cc, against a controller emulator of the test's own):
// commands go only to a controller that answered the handshake with our version; a controller
// silent for kManipulatorSilence_s is dead, and a dead controller's switches count for nothing.
#pragma once

#include <memory>
#include <string>

#include "devices/manipulator_protocol.h"

namespace interceptor::devices {

struct ManipulatorState {
  int arm_percent = 0;  // [%] 0 retracted, 100 extended
  bool switch_a = false, switch_b = false;
  bool needles_armed = false;
};

enum class ManipulatorStatus { kConnecting, kReady, kVersionMismatch, kDead };
const char* ToString(ManipulatorStatus s);

struct ManipulatorCounts {
  long lines_in = 0, lines_out = 0;
  long rejected = 0;     // garbled lines (LineParser)
  long unexpected = 0;   // well-formed lines of an unknown type or with bad fields
  long write_drops = 0;  // lines the port would not take
};

class ManipulatorLink {
 public:
  explicit ManipulatorLink(int fd);  // owns fd
  ~ManipulatorLink();
  ManipulatorLink(const ManipulatorLink&) = delete;
  ManipulatorLink& operator=(const ManipulatorLink&) = delete;
  // A serial device in raw mode at `baud` (9600 ... 230400); throws InputError saying why not.
  static std::unique_ptr<ManipulatorLink> OpenSerial(const std::string& device, int baud);
  // Parses "serial:/dev/ttyACM0:115200" into the device and the baud rate (InputError otherwise).
  static std::pair<std::string, int> ParseEndpoint(const std::string& spec);

  // One tick at now_s: reads what came, then sends what is due (hello until answered, the
  // heartbeat, the set-points when they change and every second).
  void Step(double now_s, bool extend_arm, bool arm_needles);

  ManipulatorStatus status(double now_s) const;
  bool alive(double now_s) const { return status(now_s) == ManipulatorStatus::kReady; }
  // The basket's switches (either pressed) and the arm out, from a live controller only.
  bool limit_switch(double now_s) const;
  bool arm_extended(double now_s) const;
  const ManipulatorState& state() const { return state_; }
  int controller_version() const { return controller_version_; }
  const std::string& firmware() const { return firmware_; }
  const ManipulatorCounts& counts() const { return counts_; }

 private:
  void Read(double now_s);
  void OnLine(const std::string& body, double now_s);
  void Send(const std::string& body);
  void SendDue(double now_s, bool extend_arm, bool arm_needles);

  int fd_ = -1;
  LineParser parser_;
  ManipulatorState state_;
  ManipulatorCounts counts_;
  int controller_version_ = 0;  // 0: no hello yet
  std::string firmware_;
  double heard_s_ = -1e300, hello_sent_s_ = -1e300, heartbeat_sent_s_ = -1e300, setpoints_sent_s_ = -1e300;
  int heartbeat_ = 0;
  int sent_arm_ = -1, sent_needles_ = -1;  // -1: never sent
};

}  // namespace interceptor::devices
