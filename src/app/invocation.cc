#include "app/invocation.h"

namespace interceptor {

namespace {
std::string& CommandLineStore() {
  static std::string s;
  return s;
}
std::string& VersionStore() {
  static std::string s = "interceptor";
  return s;
}
// An argument as a POSIX shell reads it back: bare when it holds only safe characters.
std::string ShellQuoted(const std::string& a) {
  if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=:,+@%") ==
                        std::string::npos)
    return a;
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

void SetInvocation(int argc, const char* const* argv, const std::string& version) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) line += ' ';
    line += ShellQuoted(argv[i]);
  }
  CommandLineStore() = line;
  VersionStore() = version;
}
const std::string& CommandLine() { return CommandLineStore(); }
const std::string& VersionString() { return VersionStore(); }

}  // namespace interceptor
