// Several opaque surfaces without intersection lines: only each pixel's nearest crossing is
// drawn, so instead of composite.frag's one pass (which every pixel pays for whole on
// llvmpipe, its shading included) nearest.frag runs once per surface, each pass keeping the
// nearest root so far (ping-pong targets) and searching its surface only in front of it, and
// shade.frag (NEAREST) shades the winner behind the depth mask, as the first-root path does.
// The rays any pass could not decide carry depth 0.25; when marks.frag's query finds any, the
// marks are read back and the CPU's certified compositing redoes those pixels whole
// (GpuRenderer::repairComposite), as on the compositing path.
#include "render/gpu/gpu_renderer.h"

#include "render/gpu/gpu_detail.h"

namespace sc {

using gpu::bindTexture;

bool GpuRenderer::nearestOnly(const RenderRequest& req) {
  if (req.intersectionLines) return false;
  for (const RenderSurface& s : req.surfaces)
    if (s.opacity < 1.0) return false;
  return true;
}

void GpuRenderer::ensureNearestTarget() {
  if (m_nearestGeneration == m_targetGeneration) return; // m_target's size, rebuilt with it
  const int width = m_target.width, height = m_target.height;
  for (NearestTarget& t : m_nearest) {
    t.roots = gl::makeFloatTexture(GL_RGBA32F, width, height, nullptr);
    t.who = gl::makeFloatTexture(GL_RG32F, width, height, nullptr);
    t.fbo = gl::Framebuffer::create();
    gl::gl.BindFramebuffer(GL_FRAMEBUFFER, t.fbo.id());
    gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.roots.id(), 0);
    gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, t.who.id(), 0);
    gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, m_target.depth.id(), 0);
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    gl::gl.DrawBuffers(2, buffers);
    if (gl::gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw gl::GlError("the nearest-root framebuffer is incomplete (RG32F targets unsupported?)");
  }
  m_nearestGeneration = m_targetGeneration;
}

bool GpuRenderer::drawNearestPasses(const RenderRequest& req, const FrustumMap& map, int width, int height,
                                    std::vector<char>& marked) {
  ensureNearestTarget();
  const float noRoot[] = {-1.0f, 0.0f, 0.0f, 0.0f}, nobody[] = {0.0f, 0.0f, 0.0f, 0.0f}, far = 1.0f;
  for (NearestTarget& t : m_nearest) {
    gl::gl.BindFramebuffer(GL_FRAMEBUFFER, t.fbo.id());
    gl::gl.ClearBufferfv(GL_COLOR, 0, noRoot);
    gl::gl.ClearBufferfv(GL_COLOR, 1, nobody);
  }
  gl::gl.Viewport(0, 0, width, height);
  gl::gl.Enable(GL_DEPTH_TEST);
  gl::gl.DepthMask(GL_TRUE);
  gl::gl.ClearBufferfv(GL_DEPTH, 0, &far);
  gl::gl.DepthFunc(GL_ALWAYS);
  const int surfaces = static_cast<int>(req.surfaces.size()), n = req.degree + 1;
  gl::Program& p = layeredProgram(gpu::Pass::Nearest, req.degree, surfaces, false, false);
  p.use();
  const bool banded = columnsOnCpu(req.degree);
  bindTexture(0, banded ? m_layerBandT : m_tLayers, p.uniform("uT"));
  bindTexture(1, m_n, p.uniform("uN"));
  bindTexture(2, banded ? m_layerBandScale : m_bound, p.uniform("uBound"));
  if (certified()) bindTexture(6, m_clip, p.uniform("uClip"));
  gl::gl.Uniform1i(p.uniform("uSurfaceTexels"), width * n * texelsPerRow(req.degree));
  if (banded) setBandedLayerUniforms(p, 5, 7);
  else gl::gl.Uniform1i(p.uniform("uBoundTexels"), static_cast<int>(boundFloats(width, req.degree) / 4));
  setSurfaceUniforms(p, req, map, width, height);
  setCompositeUniforms(p, req);
  for (int s = 0; s < surfaces; ++s) {
    const NearestTarget& into = m_nearest[s % 2];
    const NearestTarget& from = m_nearest[(s + 1) % 2];
    gl::gl.BindFramebuffer(GL_FRAMEBUFFER, into.fbo.id());
    bindTexture(3, from.roots, p.uniform("uPrevious"));
    bindTexture(4, from.who, p.uniform("uPreviousWho"));
    gl::gl.Uniform1i(p.uniform("uSurface"), s);
    setBoundUnit(p, "uBoundUnit", m_layerForms[static_cast<std::size_t>(s)], req.degree, banded);
    drawClipOutline(p, map);
  }
  const int last = (surfaces - 1) % 2;
  // Marks: the whole (surface, mark) target, only when the query finds any (most frames none).
  bool any = certified() && anyMarked(req.degree);
  if (any) {
    std::vector<float> who(static_cast<std::size_t>(width) * height * 2);
    gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m_nearest[last].fbo.id());
    gl::gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
    gl::readFloatChannels(width, height, 0, 2, who.data());
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        if (who[2 * (static_cast<std::size_t>(y) * width + x) + 1] > 0.0f)
          marked[static_cast<std::size_t>(height - 1 - y) * width + x] = 1; // rows bottom-up in GL
  }
  gl::gl.DepthMask(GL_FALSE);
  gl::gl.DepthFunc(GL_GREATER);
  drawNearestShade(req, map, width, height, last);
  gl::gl.Disable(GL_DEPTH_TEST);
  gl::gl.DepthMask(GL_TRUE);
  return any;
}

// shade.frag (NEAREST) at depth 0.5 with GL_GREATER: where a pass found a root or marked the ray.
void GpuRenderer::drawNearestShade(const RenderRequest& req, const FrustumMap& map, int width, int height, int last) {
  bindClearedShadeTarget(req);
  const int surfaces = static_cast<int>(req.surfaces.size()), n = req.degree + 1;
  gl::Program& shade = layeredProgram(gpu::Pass::Shade, req.degree, surfaces, m_target.surfaceBuffers, false);
  shade.use();
  bindTexture(0, m_nearest[last].roots, shade.uniform("uRoot"));
  bindTexture(1, m_n, shade.uniform("uN"));
  bindTexture(2, columnsOnCpu(req.degree) ? m_layerBandTPrime : m_tPrimeLayers, shade.uniform("uTPrime"));
  bindTexture(3, m_nearest[last].who, shade.uniform("uWho"));
  gl::gl.Uniform1i(shade.uniform("uSurfaceTexels"), width * n * texelsPerRow(req.degree));
  setSurfaceUniforms(shade, req, map, width, height);
  setCompositeUniforms(shade, req);
  gl::gl.DrawArrays(GL_TRIANGLES, 0, 3);
}

} // namespace sc
