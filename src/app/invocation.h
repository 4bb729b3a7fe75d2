// How this process was started, for the pages it writes (report.html names the command line
// and the version that made the run): set once by main, read by the report writer.
#pragma once

#include <string>

namespace interceptor {

void SetInvocation(int argc, const char* const* argv, const std::string& version);
// The command line, each argument shell-quoted where it needs it; empty before SetInvocation.
const std::string& CommandLine();
const std::string& VersionString();

}  // namespace interceptor
