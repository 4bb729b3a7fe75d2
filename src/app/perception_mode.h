// How a mission's vehicles perceive: the command line's --perception.
#pragma once

#include <string>

namespace interceptor {

enum class PerceptionMode {
  kOracle,  // the simulator's oracle reports what each camera sees, with noise
  kCamera,  // the cameras are rendered and the vision pipelines perceive the frames
};
const char* ToString(PerceptionMode m);
// Throws InputError naming `who` ("run", "agent", ...) for anything but "oracle" or "camera".
PerceptionMode ParsePerceptionMode(const std::string& text, const std::string& who);

}  // namespace interceptor
