#include "platform/context.h"

#include <cstdlib>

namespace sc::platform {

Backend backendNamed(const std::string& name) {
  return name == "egl" ? Backend::Egl : name == "osmesa" ? Backend::OsMesa : name == "egl-es" ? Backend::EglEs : Backend::Auto;
}

void GlContext::makeCurrent() {
  if (!bind())
    throw ContextError(backend() + ": the GL context cannot be made current on this thread (is it current in "
                                   "another? use a renderer from one thread at a time)");
  gl::gl = m_api;
}

std::string GlContext::loadEntryPoints(gl::GetProcAddress getProcAddress) {
  std::string missing = gl::loadGl(getProcAddress);
  if (missing.empty()) m_api = gl::gl;
  return missing;
}

std::unique_ptr<GlContext> createHeadlessContext(Backend backend) {
  // SURFCAST_GL picks what auto means (the test suite runs the GPU tests on OpenGL ES 3.0 so).
  if (const char* env = std::getenv("SURFCAST_GL"); backend == Backend::Auto && env) backend = backendNamed(env);
  std::string tried;
  const auto attempt = [&](const char* name, auto create) -> std::unique_ptr<GlContext> {
    std::string why;
    auto ctx = create(why);
    if (!ctx) tried += std::string(tried.empty() ? "" : "; ") + name + ": " + why;
    return ctx;
  };
  if (backend == Backend::EglEs) {
    if (auto ctx = attempt("EGL (OpenGL ES 3.0)", [](std::string& why) { return detail::createEglContext(why, true); }))
      return ctx;
    throw ContextError("no OpenGL ES 3.0 context could be created (" + tried +
                       "); install Mesa (libegl-mesa0, libgles2) or leave out --gl egl-es");
  }
  if (backend != Backend::OsMesa)
    if (auto ctx = attempt("EGL", [](std::string& why) { return detail::createEglContext(why); })) return ctx;
  if (backend != Backend::Egl)
    if (auto ctx = attempt("OSMesa", detail::createOsMesaContext)) return ctx;
  throw ContextError("no OpenGL 3.3 context could be created (" + tried +
                     "); install Mesa (libegl-mesa0, libgl1-mesa-dri) or use --renderer cpu");
}

std::string rendererString() {
  const auto str = [](GLenum e) {
    const GLubyte* s = gl::gl.GetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + " / " + str(GL_VERSION);
}

} // namespace sc::platform
