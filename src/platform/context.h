// GL contexts: headless EGL (a GPU's EGL device, or Mesa's surfaceless platform), OSMesa as a
// fallback, and (for the viewer) a GLFW window, all behind one interface. Headless never needs
// an X display. Used by app and tests only (STYLE.md: platform is not a layer below render).
#pragma once

#include "gl/gl_api.h"

#include <memory>
#include <stdexcept>
#include <string>

namespace sc::platform {

class GlContext {
public:
  virtual ~GlContext() = default;
  virtual std::string backend() const = 0; // "EGL device", "EGL surfaceless", "OSMesa"
  // Makes this context current on the calling thread: several contexts in one process (the
  // Python package's renderers) each make theirs current before they draw or free GL objects.
  virtual void makeCurrent() = 0;
};

enum class Backend { Auto, Egl, OsMesa };

// "egl", "osmesa", anything else (the CLI's "auto"): Auto.
Backend backendNamed(const std::string& name);

// No context could be had: what was tried and why each attempt failed (exit code 4).
class ContextError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Creates a headless OpenGL 3.3+ core context, makes it current and loads the GL entry
// points. Auto tries EGL (device, then surfaceless, then the default display), then OSMesa.
std::unique_ptr<GlContext> createHeadlessContext(Backend backend = Backend::Auto);

// Whether EGL lists a device that is not Mesa's software rasterizer (EGL_MESA_device_software):
// a hardware GPU. Needs no display or context (a few ms), so `--renderer auto` can ask it first.
bool hasHardwareEglDevice();

// "GL_RENDERER / GL_VERSION" of the current context.
std::string rendererString();

namespace detail {
std::unique_ptr<GlContext> createEglContext(std::string& why);
std::unique_ptr<GlContext> createOsMesaContext(std::string& why);
} // namespace detail

} // namespace sc::platform
