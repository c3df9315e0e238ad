// The tests' probe passes (probe.frag, certified_probe.frag): rows of values in a buffer texture,
// one fragment a row, float targets read back (tests/gpu_twin_test.cpp,
// tests/certified_probe_test.cpp).
#pragma once

#include "gl/gl_api.h"
#include "gl/objects.h"
#include "gl/program.h"
#include "render/gpu/gpu_detail.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <functional>
#include <vector>

namespace sc::test {

// Row r's values at texels r KR .. r KR + KR − 1, packed as lib/precision.glsl's PACK (four
// floats or two doubles a texel), KR = ceil(kr values / PACK) for the longest row `values`.
inline gpu::Words packRows(const std::vector<std::vector<double>>& rows, std::size_t values, bool inDouble) {
  const std::size_t pack = inDouble ? 2 : 4, kr = (values + pack - 1) / pack;
  gpu::Words words(rows.size() * kr * 4, 0u);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t i = 0; i < rows[r].size(); ++i) {
      std::uint32_t* texel = &words[(r * kr + i / pack) * 4];
      if (inDouble) gpu::putDouble(texel + 2 * (i % 2), rows[r][i]);
      else gpu::putFloat(texel + i % 4, rows[r][i]);
    }
  return words;
}

// Draws `program` over one fragment a row (uRows the rows' texels, `uniforms` the rest) into
// `targets` RGBA32F targets of width x 1; returns each target's floats.
inline std::vector<std::vector<float>> drawRows(gl::Program& program, const gpu::Words& words, bool inDouble,
                                                int width, int targets,
                                                const std::function<void(gl::Program&)>& uniforms) {
  const gl::BufferTexture buffer =
      gl::makeBufferTexture(inDouble ? GL_RGBA32UI : GL_RGBA32F, words.size() * sizeof(std::uint32_t), words.data());
  std::vector<gl::Texture> textures;
  std::vector<GLenum> buffers;
  const gl::Framebuffer fbo = gl::Framebuffer::create();
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, fbo.id());
  for (int t = 0; t < targets; ++t) {
    textures.push_back(gl::makeFloatTexture(GL_RGBA32F, width, 1, nullptr));
    buffers.push_back(static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + t));
    gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, buffers.back(), GL_TEXTURE_2D, textures.back().id(), 0);
  }
  gl::gl.DrawBuffers(targets, buffers.data());
  const gl::VertexArray vao = gl::VertexArray::create();
  gl::gl.BindVertexArray(vao.id());
  gl::gl.Viewport(0, 0, width, 1);
  program.use();
  gpu::bindTexture(0, buffer, program.uniform("uRows"));
  uniforms(program);
  gl::gl.DrawArrays(GL_TRIANGLES, 0, 3);
  std::vector<std::vector<float>> out;
  for (int t = 0; t < targets; ++t) {
    out.emplace_back(static_cast<std::size_t>(width) * 4);
    gl::gl.ReadBuffer(buffers[static_cast<std::size_t>(t)]);
    gl::gl.ReadPixels(0, 0, width, 1, GL_RGBA, GL_FLOAT, out.back().data());
  }
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  EXPECT_EQ(gl::checkError("a probe pass"), "");
  return out;
}

} // namespace sc::test
