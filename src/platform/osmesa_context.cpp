// OSMesa: Mesa's off-screen software renderer, the fallback when EGL gives no context. Its
// color buffer is a 1x1 dummy: Surfcast renders into its own framebuffer objects.
// libOSMesa is loaded with dlopen when the fallback is needed, not linked: linked, it pulled in
// libLLVM and its relocations at every start of surfcast, OSMesa used or not.
#include "platform/context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <array>

namespace sc::platform {
namespace {

// The four entry points Surfcast uses, from the library loaded once (never unloaded: its
// driver state outlives the contexts).
struct OsMesaApi {
  decltype(&::OSMesaCreateContextAttribs) createContextAttribs = nullptr;
  decltype(&::OSMesaMakeCurrent) makeCurrent = nullptr;
  decltype(&::OSMesaGetProcAddress) getProcAddress = nullptr;
  decltype(&::OSMesaDestroyContext) destroyContext = nullptr;
};

// Null, with why, when libOSMesa or one of its entry points is missing.
const OsMesaApi* osmesa(std::string& why) {
  static const OsMesaApi api = [] {
    OsMesaApi a;
    void* lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
    if (!lib) return a;
    a.createContextAttribs =
        reinterpret_cast<decltype(a.createContextAttribs)>(dlsym(lib, "OSMesaCreateContextAttribs"));
    a.makeCurrent = reinterpret_cast<decltype(a.makeCurrent)>(dlsym(lib, "OSMesaMakeCurrent"));
    a.getProcAddress = reinterpret_cast<decltype(a.getProcAddress)>(dlsym(lib, "OSMesaGetProcAddress"));
    a.destroyContext = reinterpret_cast<decltype(a.destroyContext)>(dlsym(lib, "OSMesaDestroyContext"));
    return a;
  }();
  if (api.createContextAttribs && api.makeCurrent && api.getProcAddress && api.destroyContext) return &api;
  why = "libOSMesa.so.8 could not be loaded (install Debian's libosmesa6)";
  return nullptr;
}

class OsMesaContext : public GlContext {
public:
  OsMesaContext(const OsMesaApi& api, OSMesaContext ctx) : m_api(api), m_ctx(ctx) {}
  ~OsMesaContext() override { m_api.destroyContext(m_ctx); }
  std::string backend() const override { return "OSMesa"; }
  void* buffer() { return m_pixel.data(); }
  std::string load();

private:
  bool bind() override { return m_api.makeCurrent(m_ctx, buffer(), GL_UNSIGNED_BYTE, 1, 1) == GL_TRUE; }
  // OSMesaMakeCurrent(NULL, NULL, ...) leaves the thread with no current context.
  void unbind() override { m_api.makeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0); }

  const OsMesaApi& m_api;
  OSMesaContext m_ctx;
  std::array<unsigned char, 4> m_pixel{};
};

gl::ProcAddress osmesaProc(const char* name) {
  std::string ignored;
  return reinterpret_cast<gl::ProcAddress>(osmesa(ignored)->getProcAddress(name));
}

std::string OsMesaContext::load() { return loadEntryPoints(osmesaProc); }

} // namespace

namespace detail {

std::unique_ptr<GlContext> createOsMesaContext(std::string& why) {
  const OsMesaApi* api = osmesa(why);
  if (!api) return nullptr;
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  const OSMesaContext raw = api->createContextAttribs(attribs, nullptr);
  if (!raw) {
    why = "OSMesaCreateContextAttribs gave no 3.3 core context";
    return nullptr;
  }
  auto ctx = std::make_unique<OsMesaContext>(*api, raw);
  if (!api->makeCurrent(raw, ctx->buffer(), GL_UNSIGNED_BYTE, 1, 1)) {
    why = "OSMesaMakeCurrent failed";
    return nullptr;
  }
  const std::string missing = ctx->load();
  if (!missing.empty()) {
    why = "GL entry point " + missing + " missing";
    return nullptr;
  }
  return ctx;
}

} // namespace detail
} // namespace sc::platform
