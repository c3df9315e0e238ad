// Headless EGL: EGL_EXT_platform_device (a GPU server's NVIDIA device is preferred), then
// EGL_MESA_platform_surfaceless (Mesa llvmpipe, as in CI), then the default display. The
// context is made current with no surface (EGL_KHR_surfaceless_context): Surfcast renders
// into its own framebuffer objects.
#include "platform/context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <system_error>
#include <vector>

namespace sc::platform {
namespace {

// Displays are per process and shared by the contexts made on them: eglTerminate frees every
// context of the display, so it runs when the last context of a display goes (the Python
// package may hold several renderers).
std::mutex displayMutex;
std::map<EGLDisplay, int> displayUsers;

void useDisplay(EGLDisplay dpy) {
  const std::lock_guard<std::mutex> lock(displayMutex);
  ++displayUsers[dpy];
}

void releaseDisplay(EGLDisplay dpy) {
  const std::lock_guard<std::mutex> lock(displayMutex);
  if (--displayUsers[dpy] > 0) return;
  displayUsers.erase(dpy);
  eglTerminate(dpy);
}

class EglContext : public GlContext {
public:
  EglContext(EGLDisplay display, EGLContext context, std::string backend)
      : m_display(display), m_context(context), m_backend(std::move(backend)) {}
  ~EglContext() override {
    if (eglGetCurrentContext() == m_context) eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(m_display, m_context);
    releaseDisplay(m_display);
  }
  std::string backend() const override { return m_backend; }
  std::string load() { return loadEntryPoints(eglProc); }

private:
  static gl::ProcAddress eglProc(const char* name) {
    return reinterpret_cast<gl::ProcAddress>(eglGetProcAddress(name));
  }
  bool bind() override {
    return eglGetCurrentContext() == m_context ||
           eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, m_context) == EGL_TRUE;
  }
  void unbind() override {
    if (eglGetCurrentContext() == m_context) eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }

  EGLDisplay m_display;
  EGLContext m_context;
  std::string m_backend;
};

bool hasExtension(const char* list, const char* ext) {
  if (!list) return false;
  const std::size_t n = std::strlen(ext);
  for (const char* p = std::strstr(list, ext); p; p = std::strstr(p + 1, ext))
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// A core 3.3 context (es: OpenGL ES 3.0, WebGL2's API) on an initialized display, current
// without a surface; or why not.
std::unique_ptr<GlContext> contextOn(EGLDisplay dpy, const std::string& backend, bool es, std::string& why) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) {
    why = "eglInitialize failed (0x" + std::to_string(eglGetError()) + ")";
    return nullptr;
  }
  useDisplay(dpy);
  if (!hasExtension(eglQueryString(dpy, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
    why = "display lacks EGL_KHR_surfaceless_context";
    releaseDisplay(dpy);
    return nullptr;
  }
  const EGLint renderable = es ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT;
  const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, renderable, EGL_SURFACE_TYPE, 0, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(dpy, configAttribs, &config, 1, &count) || count == 0) {
    // Some drivers want a pbuffer-capable config even for surfaceless use.
    const EGLint pbufferAttribs[] = {EGL_RENDERABLE_TYPE, renderable, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
    if (!eglChooseConfig(dpy, pbufferAttribs, &config, 1, &count) || count == 0) {
      why = es ? "no EGL config with OpenGL ES 3" : "no EGL config with desktop OpenGL";
      releaseDisplay(dpy);
      return nullptr;
    }
  }
  if (!eglBindAPI(es ? EGL_OPENGL_ES_API : EGL_OPENGL_API)) {
    why = es ? "eglBindAPI(EGL_OPENGL_ES_API) failed" : "eglBindAPI(EGL_OPENGL_API) failed";
    releaseDisplay(dpy);
    return nullptr;
  }
  const EGLint ctxAttribs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  const EGLint esAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
  const EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, es ? esAttribs : ctxAttribs);
  if (ctx == EGL_NO_CONTEXT) {
    why = std::string(es ? "no OpenGL ES 3.0 context" : "no OpenGL 3.3 core context") + " (0x" +
          std::to_string(eglGetError()) + ")";
    releaseDisplay(dpy);
    return nullptr;
  }
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    why = "eglMakeCurrent without a surface failed";
    eglDestroyContext(dpy, ctx);
    releaseDisplay(dpy);
    return nullptr;
  }
  auto result = std::make_unique<EglContext>(dpy, ctx, backend);
  const std::string missing = result->load();
  if (!missing.empty()) {
    why = "GL entry point " + missing + " missing";
    return nullptr;
  }
  return result;
}

// The EGL devices, NVIDIA's first.
std::vector<EGLDeviceEXT> devices() {
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(clientExt, "EGL_EXT_device_enumeration") && !hasExtension(clientExt, "EGL_EXT_device_base"))
    return {};
  auto query = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto queryString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (!query) return {};
  EGLint n = 0;
  if (!query(0, nullptr, &n) || n <= 0) return {};
  std::vector<EGLDeviceEXT> all(static_cast<std::size_t>(n));
  query(n, all.data(), &n);
  std::vector<EGLDeviceEXT> nvidia, others;
  for (EGLDeviceEXT d : all) {
    const char* ext = queryString ? queryString(d, EGL_EXTENSIONS) : nullptr;
    // Mesa's software device is skipped here: the surfaceless platform serves it.
    if (hasExtension(ext, "EGL_MESA_device_software")) continue;
    (hasExtension(ext, "EGL_NV_device_cuda") ? nvidia : others).push_back(d);
  }
  nvidia.insert(nvidia.end(), others.begin(), others.end());
  return nvidia;
}

} // namespace

namespace {

// Whether this machine has a device node a hardware EGL device needs: a DRM render node (Mesa's
// hardware drivers) or NVIDIA's control device. Without one, asking EGL is skipped: its first
// query loads the vendor libraries (Mesa's libEGL_mesa, gbm, drm, ...), a few ms of every
// process that renders on the CPU.
bool mayHaveGpuDevice() {
  std::error_code ec;
  if (std::filesystem::exists("/dev/nvidiactl", ec)) return true;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/dri", ec))
    if (entry.path().filename().string().rfind("renderD", 0) == 0) return true;
  return false;
}

} // namespace

bool hasHardwareEglDevice() { return mayHaveGpuDevice() && !devices().empty(); }

namespace detail {

std::unique_ptr<GlContext> createEglContext(std::string& why, bool es) {
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  std::string reasons;
  const auto note = [&](const std::string& what, const std::string& r) {
    reasons += (reasons.empty() ? "" : ", ") + what + ": " + r;
  };
  if (getPlatformDisplay) {
    int index = 0;
    for (EGLDeviceEXT dev : devices()) {
      std::string r;
      const EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, dev, nullptr);
      if (dpy != EGL_NO_DISPLAY)
        if (auto ctx = contextOn(dpy, "EGL device " + std::to_string(index) + (es ? " (ES 3.0)" : ""), es, r))
          return ctx;
      note("device " + std::to_string(index++), dpy == EGL_NO_DISPLAY ? "no display" : r);
    }
    std::string r;
    const EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (dpy != EGL_NO_DISPLAY)
      if (auto ctx = contextOn(dpy, es ? "EGL surfaceless (ES 3.0)" : "EGL surfaceless", es, r)) return ctx;
    note("surfaceless platform", dpy == EGL_NO_DISPLAY ? "not available" : r);
  } else {
    note("platform displays", "eglGetPlatformDisplayEXT missing");
  }
  why = reasons.empty() ? "no EGL display" : reasons;
  return nullptr;
}

} // namespace detail
} // namespace sc::platform
