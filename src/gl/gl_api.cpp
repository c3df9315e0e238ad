#include "gl/gl_api.h"

#include <cstdio>

namespace sc::gl {

Api gl;

std::string loadGl(GetProcAddress getProcAddress) {
  Api api;
#define SC_GL_LOAD(type, name)                                                                                         \
  api.name = reinterpret_cast<type>(getProcAddress("gl" #name));                                                       \
  if (!api.name) return "gl" #name;
  SC_GL_FUNCTIONS(SC_GL_LOAD)
#undef SC_GL_LOAD
  gl = api;
  return "";
}

std::string checkError(const char* step) {
  const GLenum e = gl.GetError();
  if (e == GL_NO_ERROR) return "";
  const char* name = e == GL_INVALID_ENUM                  ? "GL_INVALID_ENUM"
                     : e == GL_INVALID_VALUE               ? "GL_INVALID_VALUE"
                     : e == GL_INVALID_OPERATION           ? "GL_INVALID_OPERATION"
                     : e == GL_OUT_OF_MEMORY               ? "GL_OUT_OF_MEMORY"
                     : e == GL_INVALID_FRAMEBUFFER_OPERATION ? "GL_INVALID_FRAMEBUFFER_OPERATION"
                                                           : "unknown";
  char buf[160];
  std::snprintf(buf, sizeof buf, "GL error 0x%04x (%s) after %s", e, name, step);
  while (gl.GetError() != GL_NO_ERROR) {}
  return buf;
}

} // namespace sc::gl
