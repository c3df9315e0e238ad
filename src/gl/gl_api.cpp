#include "gl/gl_api.h"

#include <cstdio>
#include <string_view>
#include <type_traits>

namespace sc::gl {

thread_local Api gl;

namespace {

GetProcAddress g_getProcAddress = nullptr; // of the context loadGl loaded last

void APIENTRY printDebugMessage(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei, const GLchar* message,
                                const void*) {
  const char* level = severity == GL_DEBUG_SEVERITY_HIGH     ? "high"
                      : severity == GL_DEBUG_SEVERITY_MEDIUM ? "medium"
                      : severity == GL_DEBUG_SEVERITY_LOW    ? "low"
                                                             : "note";
  const char* kind = type == GL_DEBUG_TYPE_ERROR                 ? "error"
                     : type == GL_DEBUG_TYPE_PERFORMANCE         ? "performance"
                     : type == GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR ? "deprecated"
                     : type == GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR  ? "undefined behaviour"
                                                                 : "other";
  std::fprintf(stderr, "surfcast: GL debug (%s, %s, source 0x%x, id %u): %s\n", level, kind, source, id, message);
}

} // namespace

bool enableDebugOutput() {
  if (!g_getProcAddress) return false;
  auto callback = reinterpret_cast<PFNGLDEBUGMESSAGECALLBACKPROC>(g_getProcAddress("glDebugMessageCallback"));
  if (!callback) return false;
  gl.Enable(GL_DEBUG_OUTPUT);
  gl.Enable(GL_DEBUG_OUTPUT_SYNCHRONOUS); // the message arrives inside the call that caused it
  callback(printDebugMessage, nullptr);
  return gl.GetError() == GL_NO_ERROR;
}

std::string loadGl(GetProcAddress getProcAddress) {
  g_getProcAddress = getProcAddress;
  Api api;
#define SC_GL_LOAD(type, name)                                                                                         \
  api.name = reinterpret_cast<type>(getProcAddress("gl" #name));                                                       \
  if (!api.name) return "gl" #name;
  SC_GL_FUNCTIONS(SC_GL_LOAD)
#undef SC_GL_LOAD
  const auto* version = reinterpret_cast<const char*>(api.GetString(GL_VERSION));
  api.es = version && std::string_view(version).starts_with("OpenGL ES");
#define SC_GL_LOAD_DESKTOP(type, name)                                                                                 \
  api.name = reinterpret_cast<type>(getProcAddress("gl" #name));                                                       \
  if (!api.name && !api.es) return "gl" #name;
  SC_GL_DESKTOP_FUNCTIONS(SC_GL_LOAD_DESKTOP)
#undef SC_GL_LOAD_DESKTOP
  gl = api;
  return "";
}

std::string checkError(const char* step) {
  const GLenum e = gl.GetError();
  if (e == GL_NO_ERROR) return "";
  const char* name = e == GL_INVALID_ENUM                    ? "GL_INVALID_ENUM"
                     : e == GL_INVALID_VALUE                 ? "GL_INVALID_VALUE"
                     : e == GL_INVALID_OPERATION             ? "GL_INVALID_OPERATION"
                     : e == GL_OUT_OF_MEMORY                 ? "GL_OUT_OF_MEMORY"
                     : e == GL_INVALID_FRAMEBUFFER_OPERATION ? "GL_INVALID_FRAMEBUFFER_OPERATION"
                                                             : "unknown";
  char buf[160];
  std::snprintf(buf, sizeof buf, "GL error 0x%04x (%s) after %s", e, name, step);
  while (gl.GetError() != GL_NO_ERROR) {}
  return buf;
}

#ifdef __EMSCRIPTEN__
// WebGL2 through emscripten: its GL functions are JavaScript imports that exist only where the
// module names them (emscripten_webgl_get_proc_address finds none that nothing references), so
// every entry point of SC_GL_FUNCTIONS is taken by its address here. The declarations are
// those of glcorearb.h's pointer types, as functions; emscripten defines each under that name.
#define SC_GL_DECLARE(type, name) extern "C" std::remove_pointer_t<type> gl##name;
SC_GL_FUNCTIONS(SC_GL_DECLARE)
#undef SC_GL_DECLARE

ProcAddress webglProcAddress(const char* name) {
  const std::string_view wanted(name);
#define SC_GL_FIND(type, name)                                                                                         \
  if (wanted == "gl" #name) return reinterpret_cast<ProcAddress>(&gl##name);
  SC_GL_FUNCTIONS(SC_GL_FIND)
#undef SC_GL_FIND
  return nullptr;
}
#endif

} // namespace sc::gl
