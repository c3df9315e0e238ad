// The OpenGL entry points Surfcast uses, loaded at run time through the context's
// get-proc-address (EGL, OSMesa or GLFW), so one binary works with any of them: glvnd's
// libOpenGL cannot dispatch to an OSMesa context, and OSMesa's own gl* symbols would clash
// with it. Prototypes and enums come from Khronos' glcorearb.h.
//
// Usage: after a context is current, loadGl(getProcAddress); then gl.GenTextures(...).
#pragma once

#include <GL/glcorearb.h>

#include <stdexcept>
#include <string>

namespace sc::gl {

// A GL failure: a GL error, an incomplete framebuffer, a failed allocation.
class GlError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// X(type, name): one line per function; gl.name is glname.
#define SC_GL_FUNCTIONS(X)                                                                                             \
  X(PFNGLGETERRORPROC, GetError)                                                                                       \
  X(PFNGLGETSTRINGPROC, GetString)                                                                                     \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                                                                 \
  X(PFNGLVIEWPORTPROC, Viewport)                                                                                       \
  X(PFNGLFINISHPROC, Finish)                                                                                           \
  X(PFNGLDISABLEPROC, Disable)                                                                                         \
  X(PFNGLENABLEPROC, Enable)                                                                                           \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                                                                     \
  X(PFNGLDEPTHMASKPROC, DepthMask)                                                                                     \
  X(PFNGLCLEARBUFFERFVPROC, ClearBufferfv)                                                                             \
  X(PFNGLCREATESHADERPROC, CreateShader)                                                                               \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                                                               \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                                                             \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                                                                 \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                                                       \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                                                               \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                                                             \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                                                               \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                                                                 \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                                                               \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                                                     \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                                                             \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                                                                   \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                                                                   \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                                                                     \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                                                                     \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                                                                     \
  X(PFNGLUNIFORM2IPROC, Uniform2i)                                                                                     \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                                                                                     \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                                                                                     \
  X(PFNGLUNIFORM2FVPROC, Uniform2fv)                                                                                   \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                                                                   \
  X(PFNGLUNIFORM4FVPROC, Uniform4fv)                                                                                   \
  X(PFNGLGENTEXTURESPROC, GenTextures)                                                                                 \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)                                                                           \
  X(PFNGLBINDTEXTUREPROC, BindTexture)                                                                                 \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                                                             \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                                                                   \
  X(PFNGLTEXSUBIMAGE2DPROC, TexSubImage2D)                                                                             \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                                                             \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                                                                 \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                                                                         \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                                                                   \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                                                         \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)                                                               \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                                                           \
  X(PFNGLDRAWBUFFERSPROC, DrawBuffers)                                                                                 \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                                                                                   \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                                                                   \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                                                                   \
  X(PFNGLCLEARPROC, Clear)                                                                                             \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                                                         \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                                                                   \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                                                         \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                                                                                   \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                                                                   \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                                                             \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                                                                   \
  X(PFNGLBUFFERDATAPROC, BufferData)                                                                                   \
  X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                                                                             \
  X(PFNGLBINDBUFFERBASEPROC, BindBufferBase)                                                                           \
  X(PFNGLGETUNIFORMBLOCKINDEXPROC, GetUniformBlockIndex)                                                               \
  X(PFNGLUNIFORMBLOCKBINDINGPROC, UniformBlockBinding)                                                                 \
  X(PFNGLGENQUERIESPROC, GenQueries)                                                                                   \
  X(PFNGLDELETEQUERIESPROC, DeleteQueries)                                                                             \
  X(PFNGLBEGINQUERYPROC, BeginQuery)                                                                                   \
  X(PFNGLENDQUERYPROC, EndQuery)                                                                                       \
  X(PFNGLGETQUERYOBJECTUIVPROC, GetQueryObjectuiv)                                                                     \
  X(PFNGLCOLORMASKPROC, ColorMask)

// Desktop GL only: OpenGL ES 3.0 and WebGL2 have no buffer textures (gl::BufferTexture is a 2D
// texture there), and a context of theirs may leave these null.
#define SC_GL_DESKTOP_FUNCTIONS(X) X(PFNGLTEXBUFFERPROC, TexBuffer)

struct Api {
#define SC_GL_MEMBER(type, name) type name = nullptr;
  SC_GL_FUNCTIONS(SC_GL_MEMBER)
  SC_GL_DESKTOP_FUNCTIONS(SC_GL_MEMBER)
#undef SC_GL_MEMBER
  // An OpenGL ES 3.x or WebGL2 context (GL_VERSION "OpenGL ES ..."): GLSL ES 3.00 programs
  // (shaders/target/es.glsl), texel arrays in 2D textures, no fp64, no sample counts.
  bool es = false;
};

// The entry points of this thread's current context: per thread, since each thread may have
// another context current, and EGL's and OSMesa's entry points are not each other's
// (platform::GlContext::makeCurrent installs its own).
extern thread_local Api gl;

using ProcAddress = void (*)();
using GetProcAddress = ProcAddress (*)(const char* name);

#ifdef __EMSCRIPTEN__
// The web build's get-proc-address: WebGL2's functions as emscripten links them.
ProcAddress webglProcAddress(const char* name);
#endif

// Loads every entry point into this thread's gl; returns the name of the first one missing, or
// "" on success.
std::string loadGl(GetProcAddress getProcAddress);

// KHR_debug (GL 4.3, or the extension): every message of the driver goes to stderr, one line
// each, as it happens. False where the context has no KHR_debug. (surfcast --gl-debug)
bool enableDebugOutput();

// glGetError after a step, as "GL error 0x0502 (GL_INVALID_OPERATION) after STEP", or "".
std::string checkError(const char* step);

} // namespace sc::gl
