// Logging through spdlog. One named logger per process ("interceptor"), console sink on stderr,
// so stdout stays clean for --json output.
#pragma once

#include <spdlog/spdlog.h>

#include <string_view>

namespace interceptor {

// Sets up the process logger; level is one of spdlog's names (trace, debug, info, warn, error, off).
void InitLogging(std::string_view level = "warn");
spdlog::logger& Log();

}  // namespace interceptor
