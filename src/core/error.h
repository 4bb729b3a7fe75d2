// The error type for bad user input (config, command line, files). It is thrown where the
// input is read and caught at the CLI boundary, which exits with status 2. Broken developer
// assumptions use INTERCEPTOR_CHECK, which aborts; the control loop throws neither.
#pragma once

#include <stdexcept>
#include <string>

namespace interceptor {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that could not be written whole (a full disk, a file-size limit, a vanished folder):
// no fault of the input nor of ours, so the CLI exits 1 and names the file (core/file_io.h).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void CheckFailed(const char* expr, const char* file, int line, const char* msg);

}  // namespace interceptor

// An always-on assertion: a failed check is a bug, so it aborts with the location.
#define INTERCEPTOR_CHECK(cond, msg)                                         \
  do {                                                                       \
    if (!(cond)) ::interceptor::CheckFailed(#cond, __FILE__, __LINE__, msg); \
  } while (false)
