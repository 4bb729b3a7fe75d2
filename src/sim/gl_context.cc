#include "sim/gl_context.h"

#include <EGL/egl.h>
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cstdlib>
#include <vector>

namespace interceptor::sim {

const char* ToString(GlBackend b) {
  switch (b) {
    case GlBackend::kAuto: return "auto";
    case GlBackend::kEgl: return "egl";
    case GlBackend::kOsMesa: return "osmesa";
  }
  return "?";
}

bool ParseGlBackend(const std::string& text, GlBackend& b) {
  if (text == "auto")
    b = GlBackend::kAuto;
  else if (text == "egl")
    b = GlBackend::kEgl;
  else if (text == "osmesa")
    b = GlBackend::kOsMesa;
  else
    return false;
  return true;
}

namespace {

template <class F>
F Sym(void* lib, const char* name) {
  return reinterpret_cast<F>(dlsym(lib, name));
}

class EglContext final : public GlContext {
 public:
  static std::unique_ptr<GlContext> Make(std::string* error) {
    // Surfaceless: no window system, no device node needed beyond the render node.
    setenv("EGL_PLATFORM", "surfaceless", 0);
    void* lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_GLOBAL);
    if (!lib) {
      *error = "libEGL.so.1 not found";
      return nullptr;
    }
    auto ctx = std::unique_ptr<EglContext>(new EglContext());
    ctx->lib_ = lib;
    auto getDisplay = Sym<PFNEGLGETDISPLAYPROC>(lib, "eglGetDisplay");
    auto initialize = Sym<PFNEGLINITIALIZEPROC>(lib, "eglInitialize");
    auto chooseConfig = Sym<PFNEGLCHOOSECONFIGPROC>(lib, "eglChooseConfig");
    auto bindApi = Sym<PFNEGLBINDAPIPROC>(lib, "eglBindAPI");
    auto createContext = Sym<PFNEGLCREATECONTEXTPROC>(lib, "eglCreateContext");
    auto makeCurrent = Sym<PFNEGLMAKECURRENTPROC>(lib, "eglMakeCurrent");
    auto queryString = Sym<PFNEGLQUERYSTRINGPROC>(lib, "eglQueryString");
    ctx->terminate_ = Sym<PFNEGLTERMINATEPROC>(lib, "eglTerminate");
    ctx->destroy_ = Sym<PFNEGLDESTROYCONTEXTPROC>(lib, "eglDestroyContext");
    ctx->make_current_ = makeCurrent;
    if (!getDisplay || !initialize || !chooseConfig || !bindApi || !createContext || !makeCurrent) {
      *error = "libEGL lacks core entry points";
      return nullptr;
    }
    ctx->display_ = getDisplay(EGL_DEFAULT_DISPLAY);
    EGLint major = 0, minor = 0;
    if (ctx->display_ == EGL_NO_DISPLAY || !initialize(ctx->display_, &major, &minor)) {
      *error = "eglInitialize failed";
      return nullptr;
    }
    const EGLint attribs[] = {EGL_RED_SIZE,
                              8,
                              EGL_GREEN_SIZE,
                              8,
                              EGL_BLUE_SIZE,
                              8,
                              EGL_ALPHA_SIZE,
                              8,
                              EGL_DEPTH_SIZE,
                              24,
                              EGL_STENCIL_SIZE,
                              8,
                              EGL_SURFACE_TYPE,
                              EGL_PBUFFER_BIT,
                              EGL_RENDERABLE_TYPE,
                              EGL_OPENGL_BIT,
                              EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!chooseConfig(ctx->display_, attribs, &config, 1, &n) || n < 1) {
      *error = "no EGL config with a pbuffer and OpenGL";
      return nullptr;
    }
    if (!bindApi(EGL_OPENGL_API)) {
      *error = "eglBindAPI(OpenGL) failed";
      return nullptr;
    }
    ctx->context_ = createContext(ctx->display_, config, EGL_NO_CONTEXT, nullptr);
    if (ctx->context_ == EGL_NO_CONTEXT || !makeCurrent(ctx->display_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx->context_)) {
      *error = "could not make a surfaceless EGL context current";
      return nullptr;
    }
    const char* vendor = queryString ? queryString(ctx->display_, EGL_VENDOR) : nullptr;
    ctx->description_ = std::string("EGL ") + std::to_string(major) + "." + std::to_string(minor) +
                        (vendor ? std::string(" (") + vendor + ")" : "");
    return ctx;
  }
  ~EglContext() override {
    if (context_ != EGL_NO_CONTEXT && make_current_)
      make_current_(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT && destroy_) destroy_(display_, context_);
    if (display_ != EGL_NO_DISPLAY && terminate_) terminate_(display_);
    // The library stays loaded: MuJoCo holds function pointers into it.
  }
  GlBackend backend() const override { return GlBackend::kEgl; }
  std::string description() const override { return description_; }

 private:
  EglContext() = default;
  void* lib_ = nullptr;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  PFNEGLTERMINATEPROC terminate_ = nullptr;
  PFNEGLDESTROYCONTEXTPROC destroy_ = nullptr;
  PFNEGLMAKECURRENTPROC make_current_ = nullptr;
  std::string description_;
};

class OsMesaContext final : public GlContext {
 public:
  using CreateFn = OSMesaContext (*)(GLenum, GLint, GLint, GLint, OSMesaContext);
  using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  using DestroyFn = void (*)(OSMesaContext);

  static std::unique_ptr<GlContext> Make(int w, int h, std::string* error) {
    void* lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_GLOBAL);
    if (!lib) lib = dlopen("libOSMesa.so.6", RTLD_NOW | RTLD_GLOBAL);
    if (!lib) {
      *error = "libOSMesa not found";
      return nullptr;
    }
    auto create = Sym<CreateFn>(lib, "OSMesaCreateContextExt");
    auto make_current = Sym<MakeCurrentFn>(lib, "OSMesaMakeCurrent");
    auto ctx = std::unique_ptr<OsMesaContext>(new OsMesaContext());
    ctx->destroy_ = Sym<DestroyFn>(lib, "OSMesaDestroyContext");
    if (!create || !make_current) {
      *error = "libOSMesa lacks its entry points";
      return nullptr;
    }
    ctx->context_ = create(OSMESA_RGBA, 24, 8, 0, nullptr);
    // The default framebuffer is never drawn to (MuJoCo renders offscreen); it must only exist.
    ctx->buffer_.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
    if (!ctx->context_ || !make_current(ctx->context_, ctx->buffer_.data(), GL_UNSIGNED_BYTE, w, h)) {
      *error = "OSMesaMakeCurrent failed";
      return nullptr;
    }
    return ctx;
  }
  ~OsMesaContext() override {
    if (context_ && destroy_) destroy_(context_);
  }
  GlBackend backend() const override { return GlBackend::kOsMesa; }
  std::string description() const override { return "OSMesa (software)"; }

 private:
  OsMesaContext() = default;
  OSMesaContext context_ = nullptr;
  DestroyFn destroy_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> GlContext::Create(GlBackend wanted, int max_width, int max_height, std::string* error) {
  std::string egl_error, osmesa_error;
  if (wanted == GlBackend::kAuto || wanted == GlBackend::kEgl) {
    if (auto c = EglContext::Make(&egl_error)) return c;
    if (wanted == GlBackend::kEgl) {
      *error = "EGL: " + egl_error;
      return nullptr;
    }
  }
  if (auto c = OsMesaContext::Make(max_width, max_height, &osmesa_error)) return c;
  *error = (egl_error.empty() ? "" : "EGL: " + egl_error + "; ") + "OSMesa: " + osmesa_error;
  return nullptr;
}

}  // namespace interceptor::sim
