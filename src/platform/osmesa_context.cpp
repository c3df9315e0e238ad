// OSMesa: Mesa's off-screen software renderer, the fallback when EGL gives no context. Its
// color buffer is a 1x1 dummy: Surfcast renders into its own framebuffer objects.
#include "platform/context.h"

#include <GL/osmesa.h>

#include <array>

namespace sc::platform {
namespace {

class OsMesaContext : public GlContext {
public:
  explicit OsMesaContext(OSMesaContext ctx) : m_ctx(ctx) {}
  ~OsMesaContext() override { OSMesaDestroyContext(m_ctx); }
  std::string backend() const override { return "OSMesa"; }
  void* buffer() { return m_pixel.data(); }

private:
  OSMesaContext m_ctx;
  std::array<unsigned char, 4> m_pixel{};
};

gl::ProcAddress osmesaProc(const char* name) { return reinterpret_cast<gl::ProcAddress>(OSMesaGetProcAddress(name)); }

} // namespace

namespace detail {

std::unique_ptr<GlContext> createOsMesaContext(std::string& why) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  const OSMesaContext raw = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!raw) {
    why = "OSMesaCreateContextAttribs gave no 3.3 core context";
    return nullptr;
  }
  auto ctx = std::make_unique<OsMesaContext>(raw);
  if (!OSMesaMakeCurrent(raw, ctx->buffer(), GL_UNSIGNED_BYTE, 1, 1)) {
    why = "OSMesaMakeCurrent failed";
    return nullptr;
  }
  const std::string missing = gl::loadGl(osmesaProc);
  if (!missing.empty()) {
    why = "GL entry point " + missing + " missing";
    return nullptr;
  }
  return ctx;
}

} // namespace detail
} // namespace sc::platform
