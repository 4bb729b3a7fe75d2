// A headless OpenGL context for MuJoCo's renderer: EGL surfaceless first, OSMesa as fallback,
// chosen at run time. Neither library is linked: each is opened with dlopen(RTLD_GLOBAL) so that
// MuJoCo's own GL loader finds the one that was made current (a binary linking both resolves GL
// through EGL, which would make the fallback impossible).
#pragma once

#include <memory>
#include <string>

namespace interceptor::sim {

enum class GlBackend { kAuto, kEgl, kOsMesa };
const char* ToString(GlBackend b);
bool ParseGlBackend(const std::string& text, GlBackend& b);

class GlContext {
 public:
  // Makes a context current on this thread. Returns nullptr and sets *error when no backend works.
  static std::unique_ptr<GlContext> Create(GlBackend wanted, int max_width, int max_height, std::string* error);
  virtual ~GlContext() = default;
  virtual GlBackend backend() const = 0;
  virtual std::string description() const = 0;

 protected:
  GlContext() = default;
};

}  // namespace interceptor::sim
