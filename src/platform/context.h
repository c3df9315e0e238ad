// GL contexts: headless EGL (a GPU's EGL device, or Mesa's surfaceless platform), OSMesa as a
// fallback, and (for the viewer) a GLFW window, all behind one interface. Headless never needs
// an X display. Used by app and tests only (STYLE.md: platform is not a layer below render).
#pragma once

#include "gl/gl_api.h"

#include <memory>
#include <stdexcept>
#include <string>

namespace sc::platform {

// No context could be had: what was tried and why each attempt failed (exit code 4).
class ContextError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

class GlContext {
public:
  virtual ~GlContext() = default;
  virtual std::string backend() const = 0; // "EGL device", "EGL surfaceless", "OSMesa"
  // Makes this context current on the calling thread, with its own GL entry points (gl::gl is
  // per thread): several contexts in one process (the Python package's renderers, EGL and
  // OSMesa side by side, each from any thread) each make theirs current before they draw or
  // free GL objects. Throws ContextError where it cannot (current in another thread).
  void makeCurrent();
  // Leaves the calling thread with no current context, so that another thread may take this one
  // (a context is current in one thread at a time).
  void release() { unbind(); }

protected:
  // After the derived class made its context current: loads the entry points through
  // getProcAddress and keeps them for makeCurrent. Returns the first one missing, or "".
  std::string loadEntryPoints(gl::GetProcAddress getProcAddress);

private:
  virtual bool bind() = 0; // make current on this thread; false where it failed
  virtual void unbind() = 0;
  gl::Api m_api;
};

// Holds a context current for a scope (a render from any thread) and releases it after.
class CurrentContext {
public:
  explicit CurrentContext(GlContext& context) : m_context(context) { m_context.makeCurrent(); }
  ~CurrentContext() { m_context.release(); }
  CurrentContext(const CurrentContext&) = delete;
  CurrentContext& operator=(const CurrentContext&) = delete;

private:
  GlContext& m_context;
};

// EglEs: an OpenGL ES 3.0 context through EGL, the API WebGL2 gives a page: the same GLSL ES
// programs and texel arrays in 2D textures as the web build (shaders/target/es.glsl), natively.
enum class Backend { Auto, Egl, OsMesa, EglEs };

// "egl", "osmesa", "egl-es", anything else (the CLI's "auto"): Auto.
Backend backendNamed(const std::string& name);

// Creates a headless OpenGL 3.3+ core context, makes it current and loads the GL entry
// points. Auto tries EGL (device, then surfaceless, then the default display), then OSMesa;
// where the environment sets SURFCAST_GL (egl, osmesa, egl-es), Auto means that one.
std::unique_ptr<GlContext> createHeadlessContext(Backend backend = Backend::Auto);

// Whether EGL lists a device that is not Mesa's software rasterizer (EGL_MESA_device_software):
// a hardware GPU. Needs no display or context (a few ms), so `--renderer auto` can ask it first.
bool hasHardwareEglDevice();

// "GL_RENDERER / GL_VERSION" of the current context.
std::string rendererString();

namespace detail {
std::unique_ptr<GlContext> createEglContext(std::string& why, bool es = false);
std::unique_ptr<GlContext> createOsMesaContext(std::string& why);
} // namespace detail

} // namespace sc::platform
