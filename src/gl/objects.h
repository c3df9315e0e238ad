// Move-only RAII handles for GL objects, with an explicit empty state (id 0), as in Magnum:
// copying is deleted, moving transfers ownership, destruction deletes the object.
#pragma once

#include "gl/gl_api.h"

#include <cstddef>
#include <utility>

namespace sc::gl {

// Handle<Traits>: Traits::create() -> GLuint, Traits::destroy(GLuint).
template <class Traits> class Handle {
public:
  Handle() = default; // empty: owns nothing
  static Handle create() { return Handle(Traits::create()); }
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : m_id(std::exchange(o.m_id, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      m_id = std::exchange(o.m_id, 0);
    }
    return *this;
  }
  GLuint id() const { return m_id; }
  explicit operator bool() const { return m_id != 0; }
  void reset() {
    if (m_id) Traits::destroy(m_id);
    m_id = 0;
  }

private:
  explicit Handle(GLuint id) : m_id(id) {}
  GLuint m_id = 0;
};

struct TextureTraits {
  static GLuint create() {
    GLuint id = 0;
    gl.GenTextures(1, &id);
    return id;
  }
  static void destroy(GLuint id) { gl.DeleteTextures(1, &id); }
};
struct FramebufferTraits {
  static GLuint create() {
    GLuint id = 0;
    gl.GenFramebuffers(1, &id);
    return id;
  }
  static void destroy(GLuint id) { gl.DeleteFramebuffers(1, &id); }
};
struct VertexArrayTraits {
  static GLuint create() {
    GLuint id = 0;
    gl.GenVertexArrays(1, &id);
    return id;
  }
  static void destroy(GLuint id) { gl.DeleteVertexArrays(1, &id); }
};
struct ProgramTraits {
  static GLuint create() { return gl.CreateProgram(); }
  static void destroy(GLuint id) { gl.DeleteProgram(id); }
};

struct BufferTraits {
  static GLuint create() {
    GLuint id = 0;
    gl.GenBuffers(1, &id);
    return id;
  }
  static void destroy(GLuint id) { gl.DeleteBuffers(1, &id); }
};

struct QueryTraits {
  static GLuint create() {
    GLuint id = 0;
    gl.GenQueries(1, &id);
    return id;
  }
  static void destroy(GLuint id) { gl.DeleteQueries(1, &id); }
};

using Texture = Handle<TextureTraits>;
using Query = Handle<QueryTraits>;
using Buffer = Handle<BufferTraits>;
using Framebuffer = Handle<FramebufferTraits>;
using VertexArray = Handle<VertexArrayTraits>;
using ProgramHandle = Handle<ProgramTraits>;

// A float texture (GL_R32F, GL_RG32F, GL_RGBA32F, or GL_DEPTH_COMPONENT32F as a depth target)
// with nearest filtering, for texelFetch.
// Throws GlError when the driver cannot allocate it.
Texture makeFloatTexture(GLenum internalFormat, int width, int height, const float* data);

// An RGBA8 render target, linearly filtered when sampled.
Texture makeColorTexture(int width, int height);

// A texture of 32-bit words: a float format as above, or GL_RGBA32UI (read with usampler2D);
// data holds floats or unsigned ints accordingly, or is null.
Texture makeWordTexture(GLenum internalFormat, int width, int height, const void* data);

// A texel array: a buffer texture (GL_TEXTURE_BUFFER) on desktop GL, a buffer of `bytes`
// (initialised from data unless null) read in the shader with FETCH(b, i) (shaders/target/),
// texelFetch(samplerBuffer or usamplerBuffer, i). Why: on llvmpipe a 2D texelFetch treats the
// mip level as varying per pixel (8 scalar lookups of level size, stride and offset per
// fetch); a buffer fetch is one bounds-checked gather. OpenGL ES 3.0 and WebGL2 have no buffer
// textures: there it is a 2D texture (GL_NEAREST) of rows of kEsRowTexels texels, texel i at
// (i mod kEsRowTexels, i / kEsRowTexels), and `buffer` is only the staging of copyAttachment.
inline constexpr int kEsRowTexels = 4096; // shaders/target/es.glsl's FETCH: & 4095, >> 12
struct BufferTexture {
  Buffer buffer;
  Texture texture;
  std::size_t bytes = 0;     // the buffer's store (desktop), the array's size (ES)
  std::size_t esTexels = 0;  // ES: texels the 2D texture holds (a whole number of rows)
  std::size_t esStaging = 0; // ES: bytes of the staging buffer
};
// The texture target a texel array is bound to: GL_TEXTURE_BUFFER, or GL_TEXTURE_2D on ES.
inline GLenum bufferTextureTarget() { return gl.es ? GL_TEXTURE_2D : GL_TEXTURE_BUFFER; }
BufferTexture makeBufferTexture(GLenum internalFormat, std::size_t bytes, const void* data);
// `bytes` from data into `to`, made with internalFormat where it has none yet. A store of that
// size is written in place; else it is specified again, of the new size (the texture reads the
// buffer's current store). Why in place: a new store is fresh memory that a CPU-only GL's copy
// faults in page by page (certified float uploads megabytes a frame). On ES the texture is kept
// while it holds `bytes`.
void uploadBufferTexture(BufferTexture& to, GLenum internalFormat, std::size_t bytes, const void* data);

// Copies a color attachment (width x height texels) of the bound read framebuffer into a texel
// array of the same format from byte offsetBytes on, row after row, on the GPU (a pixel-pack
// copy; on ES through its staging buffer into the texture).
void copyAttachment(GLenum attachment, int width, int height, GLenum internalFormat, BufferTexture& to,
                    std::size_t offsetBytes = 0);

// Channels [first, first + channels) of every pixel of the bound read buffer, a float target,
// into out (channels floats a pixel, rows bottom-up): one glReadPixels of those channels on
// desktop GL; OpenGL ES reads a float target as RGBA only (a copy from whole texels there).
void readFloatChannels(int width, int height, int first, int channels, float* out);
// The first channel of the bound read buffer, an 8-bit normalized target, a byte a pixel (ES
// reads those as RGBA bytes only).
void readByteChannel(int width, int height, unsigned char* out);

} // namespace sc::gl
