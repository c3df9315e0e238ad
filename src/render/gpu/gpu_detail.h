// Helpers shared by the GPU renderer's files (gpu_renderer.cpp, gpu_upload.cpp,
// gpu_uniforms.cpp, gpu_readback.cpp); not part of its interface.
#pragma once

#include "core/portable.h"
#include "gl/gl_api.h"
#include "gl/objects.h"

#include <cstdint>
#include <string>
#include <vector>

namespace sc::gpu {

// Texture and uniform-block data as 32-bit words: floats in float precision; in double each
// value as the two words packDouble2x32 takes, least significant first (exact, and the
// shaders need no conversion: see shaders/lib/precision.glsl).
using Words = std::vector<std::uint32_t>;

inline void putFloat(std::uint32_t* word, double v) { word[0] = bitCast<std::uint32_t>(static_cast<float>(v)); }

inline void putDouble(std::uint32_t* word, double v) {
  const auto bits = bitCast<std::uint64_t>(v);
  word[0] = static_cast<std::uint32_t>(bits);
  word[1] = static_cast<std::uint32_t>(bits >> 32);
}

inline void bindTexture(int unit, const gl::Texture& t, GLint location, GLenum target = GL_TEXTURE_2D) {
  gl::gl.ActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
  gl::gl.BindTexture(target, t.id());
  gl::gl.Uniform1i(location, unit);
}

inline void bindTexture(int unit, const gl::BufferTexture& t, GLint location) {
  bindTexture(unit, t.texture, location, gl::bufferTextureTarget());
}

inline void throwIfError(const char* step) {
  const std::string e = gl::checkError(step);
  if (!e.empty()) throw gl::GlError(e);
}

} // namespace sc::gpu
