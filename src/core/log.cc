#include "core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <string>

namespace interceptor {

namespace {
std::shared_ptr<spdlog::logger>& Logger() {
  // shared_ptr: spdlog's registry shares ownership of its loggers.
  static std::shared_ptr<spdlog::logger> logger = spdlog::stderr_color_mt("interceptor");
  return logger;
}
}  // namespace

void InitLogging(std::string_view level) {
  Logger()->set_level(spdlog::level::from_str(std::string(level)));
  Logger()->set_pattern("[%^%l%$] %v");
}

spdlog::logger& Log() { return *Logger(); }

}  // namespace interceptor
