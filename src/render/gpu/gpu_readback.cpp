// The GPU renderer's reads from the GPU: the finished image and surface buffers, and, on the
// certified path, the marked rays (an occlusion query first, so that a frame without marks
// reads nothing back) and their repair on the CPU.
#include "render/gpu/gpu_renderer.h"

#include <algorithm>

#include "core/timing.h"
#include "render/gpu/gpu_detail.h"

namespace sc {

void GpuRenderer::readBack(int width, int height, Image* color, SurfaceBuffers* surface) {
  gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m_target.fbo.id());
  gl::gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t row = static_cast<std::size_t>(width) * 4, values = row * static_cast<std::size_t>(height);
  std::vector<float> rows;
  // GL rows run bottom-up; images run top-down.
  const auto flipInto = [&](float* dst, int channels) {
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        for (int c = 0; c < channels; ++c)
          dst[(static_cast<std::size_t>(height - 1 - y) * width + x) * channels + c] =
              rows[(static_cast<std::size_t>(y) * width + x) * 4 + c];
  };
  if (color && m_target.surfaceBuffers) {
    rows.resize(values);
    gl::gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl::gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rows.data());
    flipInto(color->pixels.data(), 4);
  } else if (color) {
    // RGBA8: flipped and scaled in one pass, with no float copy (a third of the time).
    std::vector<unsigned char> bytes(values);
    gl::gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl::gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    for (int y = 0; y < height; ++y) {
      const unsigned char* src = bytes.data() + static_cast<std::size_t>(height - 1 - y) * row;
      float* dst = color->pixels.data() + static_cast<std::size_t>(y) * row;
      for (std::size_t i = 0; i < row; ++i) dst[i] = static_cast<float>(src[i]) / 255.0f;
    }
  }
  if (surface) {
    rows.resize(values);
    std::vector<float> pos(values), nrm(values);
    gl::gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
    gl::gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rows.data());
    flipInto(pos.data(), 4);
    gl::gl.ReadBuffer(GL_COLOR_ATTACHMENT2);
    gl::gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rows.data());
    flipInto(nrm.data(), 4);
    surface->resize(width, height);
    for (std::size_t i = 0; i < static_cast<std::size_t>(width) * height; ++i) {
      if (!(pos[4 * i + 3] >= 0.0f)) continue; // miss: stays NaN
      surface->depth[i] = pos[4 * i + 3];
      for (int a = 0; a < 3; ++a) {
        surface->position[3 * i + a] = pos[4 * i + a];
        surface->normal[3 * i + a] = nrm[4 * i + a];
      }
    }
  }
  gpu::throwIfError("reading back the image");
}

// marks.frag's constant-depth triangle drawn at each of the given window depths (ndc: 2 depth
// − 1) with GL_EQUAL: it passes exactly where the root pass left that depth. Leaves the root
// pass's depth state.
void GpuRenderer::drawMarksAtDepths(int degree, std::initializer_list<float> ndcDepths) {
  gl::Program& marks = program(m_markPrograms, gpu::Pass::Marks, degree, false);
  marks.use();
  gl::gl.DepthFunc(GL_EQUAL);
  for (const float ndc : ndcDepths) {
    gl::gl.Uniform1f(marks.uniform("uNdcDepth"), ndc);
    gl::gl.DrawArrays(GL_TRIANGLES, 0, 3);
  }
  gl::gl.DepthFunc(GL_GREATER);
}

// Samples of the root pass's depth at the given window depths: drawMarksAtDepths with no
// colour writes, inside one query of `target`.
GLuint GpuRenderer::samplesAtDepths(int degree, GLenum target, std::initializer_list<float> ndcDepths,
                                    gl::Query& query) {
  gl::gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  if (query.id() == 0) query = gl::Query::create();
  gl::gl.BeginQuery(target, query.id());
  drawMarksAtDepths(degree, ndcDepths);
  gl::gl.EndQuery(target);
  gl::gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  GLuint result = 0;
  gl::gl.GetQueryObjectuiv(query.id(), GL_QUERY_RESULT, &result);
  return result;
}

// Whether root.frag marked any ray uncertain (window depth 0.25). On OpenGL ES and WebGL2:
// true, and the marks are read back every certified frame. Why: WebGL hands a query's result
// over only after the page's task has returned to the browser (GL_QUERY_RESULT never blocks
// there, it reads 0 before), so a frame cannot wait for it; asked anyway, the repair was
// skipped and uncertain rays drawn as float left them. One path for both: `--gl egl-es` runs it.
bool GpuRenderer::anyMarked(int degree) {
  if (gl::gl.es) return true;
  return samplesAtDepths(degree, GL_ANY_SAMPLES_PASSED, {-0.5f}, m_marksQuery) != 0;
}

// The rays root.frag decided on the halves of their band window (window depths 0.125 with a
// root, 0.875 without). OpenGL ES and WebGL2 count no samples (only whether any passed): there
// marks.frag writes 1 into the cleared shade target where the depth test passes (before pass 3
// clears it again), and the pixels are read back and counted, so that the plan's halves-first
// frames follow the same counts on the web as here.
long long GpuRenderer::countHalves(int degree) {
  if (!gl::gl.es) return samplesAtDepths(degree, GL_SAMPLES_PASSED, {-0.75f, 0.75f}, m_halvesQuery);
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_target.fbo.id()); // its draw buffers as they are: pass 3 clears all
  const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  gl::gl.ClearBufferfv(GL_COLOR, 0, zero);
  drawMarksAtDepths(degree, {-0.75f, 0.75f});
  const int width = m_target.width, height = m_target.height;
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m_target.fbo.id());
  gl::gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  long long count = 0;
  if (m_target.surfaceBuffers) { // a float colour target
    std::vector<float> values(pixels);
    gl::readFloatChannels(width, height, 0, 1, values.data());
    count = std::count_if(values.begin(), values.end(), [](float v) { return v > 0.5f; });
  } else {
    std::vector<unsigned char> values(pixels);
    gl::readByteChannel(width, height, values.data());
    count = std::count_if(values.begin(), values.end(), [](unsigned char v) { return v > 127; });
  }
  gpu::throwIfError("counting the rays decided on the halves");
  return count;
}

// The rays root.frag marked uncertain (roots.y = 1): read back, traced by the CPU's certified
// path (double, double-double, then the ray polynomial; render/cpu/cpu_renderer.h, traceRays)
// and written back; those with a certain root whose normal was not certain (roots.y = 2, x = w)
// get the formula's gradient at w alone (normalsFromFormula: a few tape evaluations, where a
// trace builds the ray's polynomial), so that shade.frag (which runs where the depth is 0.25) shades the repaired
// roots. A repaired hit is written as (kRepairedOffset + w, ∂g/∂u, ∂g/∂w, ∂g/∂v): the whole
// gradient from the CPU, since shade.frag's own ∂g/∂u comes from G, which cannot be trusted
// where its rays could not be (at degree 40 it drew noise for normals); w + 2 keeps w to ~2e-7,
// 1e-7 R, in float. The rays none of the CPU's paths could decide are counted in
// stats.undecided and drawn with the best guess.
void GpuRenderer::repair(const RenderRequest& req, const FrustumMap& map, int width, int height, RenderStats& stats) {
  const auto t0 = Clock::now();
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  // The marks and the roots (roots.xy): half of the texture's bytes.
  m_rootValues.resize(2 * pixels);
  gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m_target.rootFbo.id());
  gl::gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl::readFloatChannels(width, height, 0, 2, m_rootValues.data());
  std::vector<RayAnswer> rays, normals;
  for (std::size_t i = 0; i < pixels; ++i) {
    const float x = m_rootValues[2 * i], y = m_rootValues[2 * i + 1];
    // y = 1: uncertain; y = 2 with x = w below kRepairedOffset: a certain root whose normal
    // was not (root.frag, markNormalWanted). A repaired or deep root's y (∂g/∂u) is neither.
    const bool below = x < static_cast<float>(gpu::kRepairedOffset);
    const bool uncertain = y == 1.0f && below, normalWanted = y == 2.0f && below;
    if (!uncertain && !normalWanted) continue;
    RayAnswer a;
    a.p = static_cast<int>(i % static_cast<std::size_t>(width));
    a.q = height - 1 - static_cast<int>(i / static_cast<std::size_t>(width)); // rows bottom-up in GL
    a.found = normalWanted;
    a.w = x;
    (uncertain ? rays : normals).push_back(a);
  }
  stats.repaired += static_cast<long long>(rays.size());
  if (!rays.empty()) {
    RenderStats cpu;
    traceRays(m_form, *req.formula, map, width, height, rays, cpu);
    stats.undecided += cpu.undecided;
    writeRepairedRoots(rays, height);
  }
  if (!normals.empty()) {
    normalsFromFormula(*req.formula, map, width, height, positionWorld(map, height), normals, stats);
    writeRepairedRoots(normals, height);
  }
  stats.repairSeconds += secondsSince(t0);
}

// The repaired rays into the roots texture, each run of neighbours in a GL row (rays come in
// row order) with one glTexSubImage2D: the texels between runs keep root.frag's answers.
void GpuRenderer::writeRepairedRoots(const std::vector<RayAnswer>& rays, int height) {
  gl::gl.BindTexture(GL_TEXTURE_2D, m_target.roots.id());
  gl::gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  std::vector<float> run;
  for (std::size_t i = 0; i < rays.size();) {
    std::size_t end = i + 1;
    while (end < rays.size() && rays[end].q == rays[i].q && rays[end].p == rays[end - 1].p + 1) ++end;
    run.clear();
    for (std::size_t r = i; r < end; ++r) {
      const RayAnswer& a = rays[r];
      run.insert(run.end(), {a.found ? static_cast<float>(gpu::kRepairedOffset + a.w) : -1.0f, static_cast<float>(a.gu),
                             static_cast<float>(a.gw), static_cast<float>(a.gv)});
    }
    gl::gl.TexSubImage2D(GL_TEXTURE_2D, 0, rays[i].p, height - 1 - rays[i].q, static_cast<GLsizei>(end - i), 1,
                         GL_RGBA, GL_FLOAT, run.data());
    i = end;
  }
  gl::gl.BindTexture(GL_TEXTURE_2D, 0);
}

} // namespace sc
