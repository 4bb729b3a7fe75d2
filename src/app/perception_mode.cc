#include "app/perception_mode.h"

#include "core/error.h"

namespace interceptor {

const char* ToString(PerceptionMode m) {
  switch (m) {
    case PerceptionMode::kOracle: return "oracle";
    case PerceptionMode::kCamera: return "camera";
  }
  return "?";
}

PerceptionMode ParsePerceptionMode(const std::string& text, const std::string& who) {
  for (PerceptionMode m : {PerceptionMode::kOracle, PerceptionMode::kCamera})
    if (text == ToString(m)) return m;
  throw InputError(who + ": --perception must be camera or oracle");
}

}  // namespace interceptor
