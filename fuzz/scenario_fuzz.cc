// libFuzzer target for the scenario loader: any input either loads or throws InputError;
// nothing else may escape, crash, or hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const interceptor::Scenario s = interceptor::LoadScenarioFromString(text, "fuzz.yaml");
    // What loads must show and reload to the same thing.
    const std::string shown = interceptor::ScenarioToYaml(s);
    const interceptor::Scenario again = interceptor::LoadScenarioFromString(shown, "shown.yaml");
    if (interceptor::ScenarioToYaml(again) != shown) __builtin_trap();
  } catch (const interceptor::InputError&) {
  }
  return 0;
}
