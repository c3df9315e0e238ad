#include "gl/objects.h"

#include <algorithm>
#include <string>
#include <vector>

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

namespace {

std::size_t texelBytes(GLenum internalFormat) {
  switch (internalFormat) {
  case GL_R32F: return 4;
  case GL_RG32F: return 8;
  default: return 16; // GL_RGBA32F, GL_RGBA32UI
  }
}

// ES: a texel array's texture is bound to GL_TEXTURE_2D of the active unit while it is written,
// which on desktop GL holds none of them (they bind to GL_TEXTURE_BUFFER): the unit's 2D
// texture is put back after, so that writing one never unbinds what a pass reads (the column
// pass's M while G and T are written for each surface).
class KeepTexture2D {
public:
  KeepTexture2D() { gl.GetIntegerv(GL_TEXTURE_BINDING_2D, &m_id); }
  ~KeepTexture2D() { gl.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(m_id)); }
  KeepTexture2D(const KeepTexture2D&) = delete;
  KeepTexture2D& operator=(const KeepTexture2D&) = delete;

private:
  GLint m_id = 0;
};

// ES: texels [first, first + count) of the bound 2D texel array, texel `first` at byte `offset`
// of data (client memory), or, where data is null, of the bound GL_PIXEL_UNPACK_BUFFER: a
// partial row, whole rows, a partial row.
void writeEsTexels(GLenum internalFormat, std::size_t first, std::size_t count, const void* data, std::size_t offset) {
  const std::size_t size = texelBytes(internalFormat);
  const std::size_t row = kEsRowTexels;
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  while (count > 0) {
    const std::size_t x = first % row, y = first / row;
    const std::size_t width = x != 0 || count < row ? std::min(count, row - x) : row;
    const std::size_t rows = width == row ? count / row : 1;
    const void* source = data ? static_cast<const void*>(static_cast<const char*>(data) + offset)
                              : reinterpret_cast<const void*>(offset); // NOLINT: an offset into the unpack buffer
    gl.TexSubImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(x), static_cast<GLint>(y), static_cast<GLsizei>(width),
                     static_cast<GLsizei>(rows), formatOf(internalFormat), typeOf(internalFormat), source);
    first += width * rows;
    count -= width * rows;
    offset += width * rows * size;
  }
}

// ES: a 2D texture that holds `bytes` of texels, in whole rows of kEsRowTexels (one shorter
// row while they fit in one).
BufferTexture makeEsTexelArray(GLenum internalFormat, std::size_t bytes) {
  const std::size_t texels = std::max<std::size_t>(1, (bytes + texelBytes(internalFormat) - 1) / texelBytes(internalFormat));
  const std::size_t width = std::min<std::size_t>(texels, kEsRowTexels);
  const std::size_t height = (texels + width - 1) / width;
  GLint maxSize = 0;
  gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  if (height > static_cast<std::size_t>(maxSize))
    throw GlError("a texel array of " + std::to_string(texels) + " texels exceeds this GL's " + std::to_string(maxSize) +
                  " rows of " + std::to_string(kEsRowTexels) + ": lower --size");
  BufferTexture t;
  t.texture = newTexture(GL_NEAREST);
  gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internalFormat), static_cast<GLsizei>(width),
                static_cast<GLsizei>(height), 0, formatOf(internalFormat), typeOf(internalFormat), nullptr);
  t.bytes = bytes;
  t.esTexels = width * height;
  return t;
}

} // namespace

BufferTexture makeBufferTexture(GLenum internalFormat, std::size_t bytes, const void* data) {
  if (gl.es) {
    const KeepTexture2D keep;
    BufferTexture t = makeEsTexelArray(internalFormat, bytes);
    if (data) writeEsTexels(internalFormat, 0, bytes / texelBytes(internalFormat), data, 0);
    const std::string err = checkError("allocating a texel array");
    if (!err.empty()) throw GlError(err + " (" + std::to_string(bytes) + " bytes): lower --size");
    return t;
  }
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
  if (to.texture.id() == 0 || (gl.es && bytes > to.esTexels * texelBytes(internalFormat))) {
    to = makeBufferTexture(internalFormat, bytes, data);
    return;
  }
  if (gl.es) {
    const KeepTexture2D keep;
    to.bytes = bytes;
    gl.BindTexture(GL_TEXTURE_2D, to.texture.id());
    if (data) writeEsTexels(internalFormat, 0, bytes / texelBytes(internalFormat), data, 0);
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

void copyAttachment(GLenum attachment, int width, int height, GLenum internalFormat, BufferTexture& to,
                    std::size_t offsetBytes) {
  if (gl.es && (!to.buffer || to.esStaging < to.bytes)) {
    to.buffer = Buffer::create();
    gl.BindBuffer(GL_PIXEL_PACK_BUFFER, to.buffer.id());
    gl.BufferData(GL_PIXEL_PACK_BUFFER, static_cast<GLsizeiptr>(to.bytes), nullptr, GL_STREAM_COPY);
    to.esStaging = to.bytes;
  }
  gl.BindBuffer(GL_PIXEL_PACK_BUFFER, to.buffer.id());
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadBuffer(attachment);
  gl.ReadPixels(0, 0, width, height, formatOf(internalFormat), typeOf(internalFormat),
                reinterpret_cast<void*>(offsetBytes)); // NOLINT: an offset into the pack buffer
  gl.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  if (!gl.es) return;
  // ES: from the staging buffer into the texture's texels from offsetBytes on.
  const KeepTexture2D keep;
  gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, to.buffer.id());
  gl.BindTexture(GL_TEXTURE_2D, to.texture.id());
  writeEsTexels(internalFormat, offsetBytes / texelBytes(internalFormat),
                static_cast<std::size_t>(width) * static_cast<std::size_t>(height), nullptr, offsetBytes);
  gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
}

namespace {

// The desktop format that reads channels [first, first + channels) alone, or 0.
GLenum channelFormat(int first, int channels) {
  if (first == 0) return channels == 1 ? GL_RED : channels == 2 ? GL_RG : channels == 3 ? GL_RGB : GL_RGBA;
  if (channels == 1) return first == 1 ? GL_GREEN : first == 2 ? GL_BLUE : 0;
  return 0;
}

} // namespace

void readFloatChannels(int width, int height, int first, int channels, float* out) {
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  const GLenum format = channelFormat(first, channels);
  if (!gl.es && format != 0) {
    gl.ReadPixels(0, 0, width, height, format, GL_FLOAT, out);
    return;
  }
  if (first == 0 && channels == 4) {
    gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, out);
    return;
  }
  std::vector<float> texels(4 * pixels);
  gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, texels.data());
  for (std::size_t i = 0; i < pixels; ++i)
    for (int c = 0; c < channels; ++c) out[i * channels + c] = texels[4 * i + first + c];
}

void readByteChannel(int width, int height, unsigned char* out) {
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  if (!gl.es) {
    gl.ReadPixels(0, 0, width, height, GL_RED, GL_UNSIGNED_BYTE, out);
    return;
  }
  std::vector<unsigned char> texels(4 * pixels);
  gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
  for (std::size_t i = 0; i < pixels; ++i) out[i] = texels[4 * i];
}

} // namespace sc::gl
