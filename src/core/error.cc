#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace interceptor {

void CheckFailed(const char* expr, const char* file, int line, const char* msg) {
  std::fprintf(stderr, "%s:%d: check failed: %s: %s\n", file, line, expr, msg);
  std::abort();
}

}  // namespace interceptor
