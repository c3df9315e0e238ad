#include "platform/context.h"

namespace sc::platform {

Backend backendNamed(const std::string& name) {
  return name == "egl" ? Backend::Egl : name == "osmesa" ? Backend::OsMesa : Backend::Auto;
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
  std::string tried;
  const auto attempt = [&](const char* name, auto create) -> std::unique_ptr<GlContext> {
    std::string why;
    auto ctx = create(why);
    if (!ctx) tried += std::string(tried.empty() ? "" : "; ") + name + ": " + why;
    return ctx;
  };
  if (backend != Backend::OsMesa)
    if (auto ctx = attempt("EGL", detail::createEglContext)) return ctx;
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
