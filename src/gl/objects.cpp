#include "gl/objects.h"

#include <string>

namespace sc::gl {
namespace {

GLenum formatOf(GLenum internalFormat) {
  switch (internalFormat) {
  case GL_R32F:
  case GL_R8: return GL_RED;
  case GL_RG32F: return GL_RG;
  case GL_RGBA32UI: return GL_RGBA_INTEGER;
  case GL_DEPTH_COMPONENT32F: return GL_DEPTH_COMPONENT;
  default: return GL_RGBA;
  }
}

GLenum typeOf(GLenum internalFormat) {
  if (internalFormat == GL_R8) return GL_UNSIGNED_BYTE;
  return internalFormat == GL_RGBA32UI ? GL_UNSIGNED_INT : GL_FLOAT;
}

// A new texture, bound, with one filter for both directions and edges clamped.
Texture newTexture(GLint filter) {
  Texture t = Texture::create();
  gl.BindTexture(GL_TEXTURE_2D, t.id());
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

} // namespace

Texture makeWordTexture(GLenum internalFormat, int width, int height, const void* data) {
  Texture t = newTexture(GL_NEAREST);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internalFormat), width, height, 0, formatOf(internalFormat),
                typeOf(internalFormat), data);
  const std::string err = checkError("allocating a texture");
  if (!err.empty())
    throw GlError(err + " (" + std::to_string(width) + "x" + std::to_string(height) + " texture): lower --size");
  return t;
}

Texture makeFloatTexture(GLenum internalFormat, int width, int height, const float* data) {
  return makeWordTexture(internalFormat, width, height, data);
}

Texture makeColorTexture(int width, int height) {
  // Linear: shown scaled by the viewer (reduced-resolution previews, supersampled refinements).
  Texture t = newTexture(GL_LINEAR);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  const std::string err = checkError("allocating a color target");
  if (!err.empty())
    throw GlError(err + " (" + std::to_string(width) + "x" + std::to_string(height) + "): lower --size");
  return t;
}

BufferTexture makeBufferTexture(GLenum internalFormat, std::size_t bytes, const void* data) {
  BufferTexture t{Buffer::create(), Texture::create(), bytes};
  gl.BindBuffer(GL_TEXTURE_BUFFER, t.buffer.id());
  gl.BufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(bytes), data, data ? GL_STATIC_DRAW : GL_STREAM_COPY);
  gl.BindTexture(GL_TEXTURE_BUFFER, t.texture.id());
  gl.TexBuffer(GL_TEXTURE_BUFFER, internalFormat, t.buffer.id());
  gl.BindBuffer(GL_TEXTURE_BUFFER, 0);
  const std::string err = checkError("allocating a buffer texture");
  if (!err.empty()) throw GlError(err + " (" + std::to_string(bytes) + " bytes): lower --size");
  return t;
}

void uploadBufferTexture(BufferTexture& to, GLenum internalFormat, std::size_t bytes, const void* data) {
  if (to.texture.id() == 0) {
    to = makeBufferTexture(internalFormat, bytes, data);
    return;
  }
  gl.BindBuffer(GL_TEXTURE_BUFFER, to.buffer.id());
  if (bytes == to.bytes && data) {
    gl.BufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
  } else {
    gl.BufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(bytes), data, GL_STREAM_DRAW);
    to.bytes = bytes;
  }
  gl.BindBuffer(GL_TEXTURE_BUFFER, 0);
}

void copyAttachment(GLenum attachment, int width, int height, GLenum internalFormat, const BufferTexture& to,
                    std::size_t offsetBytes) {
  gl.BindBuffer(GL_PIXEL_PACK_BUFFER, to.buffer.id());
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadBuffer(attachment);
  gl.ReadPixels(0, 0, width, height, formatOf(internalFormat), typeOf(internalFormat),
                reinterpret_cast<void*>(offsetBytes)); // NOLINT: an offset into the pack buffer
  gl.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
}

} // namespace sc::gl
