// The serial line protocol between the companion computer and the arm and gripper controller
// (an Arduino-class board: the arm's extension, the basket's limit switches, the popper's
// needles). One message a line, NMEA-like:
//
//   $BODY*HH\r\n      BODY: comma-separated fields, the first the message's type; HH: the XOR of
//                     BODY's bytes, two upper-case hex digits; at most kMaxLineLength bytes.
//
//   companion -> controller            controller -> companion
//   HELLO,<version>                    HELLO,<version>,<firmware>
//   HB,<n>        every 0.2 s          HB,<n>        every 0.2 s
//   ARM,<0|1>     retract / extend     STATE,<arm %>,<switch A>,<switch B>,<needles>  20 Hz and on change
//   NEEDLES,<0|1> disarm / arm
//
// A controller that hears no HB for kSilence retracts the arm and disarms the needles; a
// companion that hears nothing for kSilence takes the controller for dead and stops counting on
// the basket's switches. README's "The manipulator's serial line" has the table; the controller's
// side is hardware/manipulator/manipulator.ino. Guarded by manipulator_protocol_test.cc.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace interceptor::devices {

inline constexpr int kManipulatorProtocolVersion = 1;
inline constexpr std::size_t kMaxLineLength = 80;
inline constexpr double kManipulatorSilence_s = 1.0;
inline constexpr double kManipulatorHeartbeat_s = 0.2;

// "$BODY*HH\r\n".
std::string EncodeLine(std::string_view body);

enum class LineFault { kTooLong, kNoStart, kNoChecksum, kBadChecksum };
const char* ToString(LineFault f);

// Bytes in, the bodies of whole, well-formed lines out; a bad line is dropped and counted.
class LineParser {
 public:
  void Feed(std::string_view bytes, std::vector<std::string>& bodies);
  long rejected() const { return rejected_; }
  const std::optional<LineFault>& last_fault() const { return last_fault_; }

 private:
  std::optional<std::string> Body(const std::string& line);  // without the \r
  std::string line_;
  bool overflow_ = false;
  long rejected_ = 0;
  std::optional<LineFault> last_fault_;
};

// A line's fields (its body split on commas).
std::vector<std::string> Fields(std::string_view body);
// A field of decimal digits only, in [lo, hi]; false (out untouched) otherwise.
bool ParseField(std::string_view s, int lo, int hi, int& out);

}  // namespace interceptor::devices
