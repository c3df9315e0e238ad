// The GPU renderer's compositing path (RenderRequest::surfaces): every surface's G through the
// column pass into one buffer of T (surface after surface), then composite.frag over the clip
// outline: all crossings, merged by depth, shaded, blended front to back. On the certified path
// the pixels with any uncertain decision are marked, and the CPU's certified compositing
// (render/cpu/cpu_layers.h, the same merge in double, double-double and the exact ray
// polynomial) redoes them whole: colour, surface buffers and crossings.
#include "render/gpu/gpu_renderer.h"

#include "core/timing.h"
#include "render/cpu/cpu_layers.h"
#include "render/gpu/gpu_detail.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

namespace sc {
namespace {

using gpu::bindTexture;
using gpu::throwIfError;

// A pixel of the GPU's targets (rows bottom-up) in image order (rows from the top).
std::size_t imageIndex(std::size_t glIndex, int width, int height) {
  const std::size_t x = glIndex % static_cast<std::size_t>(width), y = glIndex / static_cast<std::size_t>(width);
  return (static_cast<std::size_t>(height) - 1 - y) * static_cast<std::size_t>(width) + x;
}

std::vector<float> readAttachment(GLenum attachment, int channels, int width, int height) {
  std::vector<float> values(static_cast<std::size_t>(width) * height * static_cast<std::size_t>(channels));
  gl::gl.ReadBuffer(attachment);
  gl::readFloatChannels(width, height, 0, channels, values.data());
  return values;
}

} // namespace

gl::Program& GpuRenderer::layeredProgram(gpu::Pass pass, int degree, int surfaces, bool surfaceBuffers,
                                         bool rootLayers) {
  const bool useDouble = usesDouble(degree);
  const bool banded = (pass == gpu::Pass::Composite || pass == gpu::Pass::Nearest) && columnsOnCpu(degree);
  const int key = (((((static_cast<int>(pass) * 64 + degree) * 16 + surfaces) * 2 + (surfaceBuffers ? 1 : 0)) * 2 +
                    (rootLayers ? 1 : 0)) *
                       2 +
                   (useDouble ? 1 : 0)) *
                      2 +
                  (banded ? 1 : 0);
  auto it = m_compositePrograms.find(key);
  if (it != m_compositePrograms.end()) return it->second;
  gpu::ProgramConfig config;
  config.degree = degree;
  config.coefficients = coefficientArraySize(degree);
  config.texelsPerRow = texelsPerRow(degree);
  config.blockTexels = blockTexels(degree);
  config.surfaceBuffers = surfaceBuffers;
  config.inDouble = useDouble;
  config.certified = true;
  config.localBounds = localBounds(degree);
  config.surfaces = surfaces;
  config.rootLayers = rootLayers;
  config.bandedLayers = banded;
  config.halvesFirst = banded && degree >= CertifiedFramePlan::kHalvesFirstMinDegree; // lib/band_halves.glsl
  config.nearest = pass == gpu::Pass::Shade;
  m_builtProgram = true;
  return m_compositePrograms.emplace(key, gpu::buildPass(pass, config)).first->second;
}

// composite.frag's targets: the shared colour (and position, normal) textures of m_target, a
// mark; for the roots AOV four RGBA32F targets of crossings (two per texel) and the mark. Of
// m_target's size, rebuilt with it (its generation).
void GpuRenderer::ensureCompositeTarget() {
  if (m_compositeGeneration == m_targetGeneration) return;
  const int width = m_target.width, height = m_target.height;
  // R8: read back every frame as bytes with no conversion (R32F read into bytes was most of
  // the readback on llvmpipe).
  m_mark = gl::makeWordTexture(GL_R8, width, height, nullptr);
  m_compositeFbo = gl::Framebuffer::create();
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_compositeFbo.id());
  std::vector<const gl::Texture*> targets{&m_target.color};
  if (m_target.surfaceBuffers) targets.insert(targets.end(), {&m_target.position, &m_target.normal});
  targets.push_back(&m_mark);
  std::vector<GLenum> buffers;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    buffers.push_back(static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i));
    gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, buffers.back(), GL_TEXTURE_2D, targets[i]->id(), 0);
  }
  gl::gl.DrawBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
  if (gl::gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw gl::GlError("the compositing framebuffer is incomplete (R8 targets unsupported?)");
  m_rootLayersFbo = gl::Framebuffer::create();
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_rootLayersFbo.id());
  buffers.clear();
  for (int i = 0; i < 5; ++i) {
    if (i < 4) m_rootLayerTargets[i] = gl::makeFloatTexture(GL_RGBA32F, width, height, nullptr);
    buffers.push_back(static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i));
    gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, buffers.back(), GL_TEXTURE_2D,
                                i < 4 ? m_rootLayerTargets[i].id() : m_mark.id(), 0);
  }
  gl::gl.DrawBuffers(5, buffers.data());
  if (gl::gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw gl::GlError("the crossings framebuffer is incomplete (five RGBA32F targets unsupported?)");
  m_compositeGeneration = m_targetGeneration;
}

// Pass 1 for every surface: its G uploaded, T and T' into the buffers at surface s's offset;
// and the certified bounds B of every surface, one after another.
void GpuRenderer::uploadCompositeColumns(const RenderRequest& req, int width) {
  const int n = req.degree + 1, kp = texelsPerRow(req.degree);
  const std::size_t surfaces = req.surfaces.size();
  const std::size_t tBytes = static_cast<std::size_t>(n) * kp * width * 16;
  if (m_tLayers.texture.id() == 0 || m_layerBytes != tBytes * surfaces) {
    m_tLayers = gl::makeBufferTexture(texelFormat(req.degree), tBytes * surfaces, nullptr);
    m_tPrimeLayers = gl::makeBufferTexture(texelFormat(req.degree), tBytes * surfaces, nullptr);
    m_layerBytes = tBytes * surfaces;
  }
  gl::Program& column = program(m_columnPrograms, gpu::Pass::Column, req.degree, false);
  column.use();
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_columnFbo.id());
  gl::gl.Viewport(0, 0, n * kp, width);
  bindTexture(1, m_m, column.uniform("uM"));
  gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m_columnFbo.id());
  for (std::size_t s = 0; s < surfaces; ++s) {
    uploadCoefficients(m_layerForms[s], req.degree);
    if (coefficientsInUniformBlock(req.degree)) gl::gl.BindBufferBase(GL_UNIFORM_BUFFER, 0, m_gBlock.id());
    else bindTexture(0, m_g, column.uniform("uG"));
    gl::gl.DrawArrays(GL_TRIANGLES, 0, 3);
    gl::copyAttachment(GL_COLOR_ATTACHMENT0, n * kp, width, texelFormat(req.degree), m_tLayers, s * tBytes);
    gl::copyAttachment(GL_COLOR_ATTACHMENT1, n * kp, width, texelFormat(req.degree), m_tPrimeLayers, s * tBytes);
  }
  const std::size_t floats = boundFloats(width, req.degree);
  m_boundValues.assign(floats * surfaces, 0.0f);
  for (std::size_t s = 0; s < surfaces; ++s)
    computeBound(m_layerForms[s], width, req.degree, m_boundValues.data() + s * floats);
  uploadBoundValues();
}

// lib/band_halves.glsl's textures (on units basisUnit, windowUnit) and offsets, and the scales'
// offset uBoundTexels, for composite.frag and nearest.frag with BANDED_LAYERS.
void GpuRenderer::setBandedLayerUniforms(gl::Program& p, int basisUnit, int windowUnit) {
  const ColumnBands& b = m_layerBands; // every surface's of the same layout
  bindTexture(basisUnit, m_bandBasis, p.uniform("uBandN"));
  bindTexture(windowUnit, m_layerBandWindow, p.uniform("uBandWindow"));
  gl::gl.Uniform1i(p.uniform("uBandRows"), b.bandRows);
  gl::gl.Uniform1i(p.uniform("uBandTexels"), static_cast<int>(b.t.size() / 4));
  gl::gl.Uniform1i(p.uniform("uWindowTexels"), static_cast<int>(b.window.size() / 4));
  gl::gl.Uniform1i(p.uniform("uBoundTexels"), static_cast<int>(b.scale.size() / 4));
}

// composite.frag over the clip outline: colour (layerGroup < 0) or crossings 8 g .. 8 g + 7.
void GpuRenderer::drawComposite(const RenderRequest& req, const FrustumMap& map, int width, int height,
                                int layerGroup) {
  const bool rootLayers = layerGroup >= 0;
  const bool surfaceBuffers = !rootLayers && m_target.surfaceBuffers;
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, rootLayers ? m_rootLayersFbo.id() : m_compositeFbo.id());
  gl::gl.Viewport(0, 0, width, height);
  gl::gl.Disable(GL_DEPTH_TEST);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float none[] = {nan, nan, nan, nan}, zero[] = {0.0f, 0.0f, 0.0f, 0.0f}, miss[] = {0.0f, 0.0f, 0.0f, -1.0f};
  const glm::vec4 background(req.shading.background);
  if (rootLayers) {
    for (int i = 0; i < 4; ++i) gl::gl.ClearBufferfv(GL_COLOR, i, none);
    gl::gl.ClearBufferfv(GL_COLOR, 4, zero);
  } else {
    gl::gl.ClearBufferfv(GL_COLOR, 0, &background.x);
    if (surfaceBuffers) {
      gl::gl.ClearBufferfv(GL_COLOR, 1, miss);
      gl::gl.ClearBufferfv(GL_COLOR, 2, zero);
    }
    gl::gl.ClearBufferfv(GL_COLOR, surfaceBuffers ? 3 : 1, zero);
  }
  const int surfaces = static_cast<int>(req.surfaces.size());
  gl::Program& p = layeredProgram(gpu::Pass::Composite, req.degree, surfaces, surfaceBuffers, rootLayers);
  p.use();
  const bool banded = columnsOnCpu(req.degree);
  bindTexture(0, banded ? m_layerBandT : m_tLayers, p.uniform("uT"));
  bindTexture(1, m_n, p.uniform("uN"));
  bindTexture(2, banded ? m_layerBandScale : m_bound, p.uniform("uBound"));
  bindTexture(3, banded ? m_layerBandTPrime : m_tPrimeLayers, p.uniform("uTPrime"));
  if (certified()) bindTexture(6, m_clip, p.uniform("uClip"));
  const int n = req.degree + 1;
  gl::gl.Uniform1i(p.uniform("uSurfaceTexels"), width * n * texelsPerRow(req.degree)); // T' (and T unbanded)
  if (banded) setBandedLayerUniforms(p, 4, 5);
  else gl::gl.Uniform1i(p.uniform("uBoundTexels"), static_cast<int>(boundFloats(width, req.degree) / 4));
  if (rootLayers) gl::gl.Uniform1i(p.uniform("uLayerGroup"), layerGroup);
  setSurfaceUniforms(p, req, map, width, height);
  setCompositeUniforms(p, req);
  drawClipOutline(p, map);
}

// The crossings of the roots AOV into surface (whose other buffers readBack filled): composite.frag
// with ROOT_LAYERS, eight crossings per pass; its marks join `marked`.
void GpuRenderer::readRootLayers(const RenderRequest& req, const FrustumMap& map, int width, int height,
                                 SurfaceBuffers& surface, std::vector<char>& marked) {
  const std::size_t pixels = static_cast<std::size_t>(width) * height, layers = static_cast<std::size_t>(req.layers);
  surface.layers = req.layers;
  surface.layerDepth.assign(pixels * layers, std::numeric_limits<double>::quiet_NaN());
  surface.layerSurface.assign(pixels * layers, std::numeric_limits<double>::quiet_NaN());
  for (int group = 0; 8 * group < req.layers; ++group) {
    drawComposite(req, map, width, height, group);
    gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m_rootLayersFbo.id());
    for (int t = 0; t < 4; ++t) {
      const std::vector<float> v =
          readAttachment(static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + t), 4, width, height);
      for (std::size_t i = 0; i < pixels; ++i)
        for (int half = 0; half < 2; ++half) {
          const std::size_t layer = static_cast<std::size_t>(8 * group + 2 * t + half);
          if (layer >= layers) continue;
          const std::size_t at = imageIndex(i, width, height) * layers + layer;
          surface.layerDepth[at] = v[4 * i + 2 * static_cast<std::size_t>(half)];
          const float index = v[4 * i + 2 * static_cast<std::size_t>(half) + 1];
          // composite.frag writes the surface's position in the request; the AOV wants its index in the scene.
          surface.layerSurface[at] =
              std::isnan(index) ? static_cast<double>(index) : req.surfaces[static_cast<std::size_t>(index)].index;
        }
    }
    if (certified()) markFrom(GL_COLOR_ATTACHMENT4, width, height, marked);
  }
}

// Read every frame: as bytes (the mark is 0 or 1), a quarter of the float target's size.
void GpuRenderer::markFrom(GLenum attachment, int width, int height, std::vector<char>& marked) {
  std::vector<unsigned char> marks(static_cast<std::size_t>(width) * height);
  gl::gl.ReadBuffer(attachment);
  gl::readByteChannel(width, height, marks.data());
  for (std::size_t i = 0; i < marks.size(); ++i)
    if (marks[i] != 0) marked[imageIndex(i, width, height)] = 1;
}

// The marked pixels, redone whole by the CPU's certified compositing, on every core: rows with
// marks shared out, each row's contraction made once (without fp64, a fifth of Barth's pixels).
void GpuRenderer::repairComposite(const RenderRequest& req, const FrustumMap& map, int width, int height,
                                  const std::vector<char>& marked, Image* color, SurfaceBuffers* surface,
                                  RenderStats& stats) {
  const auto t0 = Clock::now();
  const PixelBasis columns = makePixelBasis(width, req.degree), rows = makePixelBasis(height, req.degree);
  const cpu::LayerTracer tracer(req, m_layerForms, map, columns, rows,
                                cpu::TraceTarget{width, height, nullptr, nullptr});
  std::vector<int> markedRows;
  for (int q = 0; q < height; ++q) {
    const char* row = marked.data() + static_cast<std::size_t>(q) * width;
    if (std::find(row, row + width, 1) != row + width) markedRows.push_back(q);
  }
  // As the target would hold it: 8 bits a channel unless the targets are float (surface buffers).
  const double levels = m_target.surfaceBuffers ? 0.0 : 255.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  const auto worker = [&] {
    std::vector<cpu::RowScratch> scratch;
    std::vector<cpu::RayLayer> crossings(static_cast<std::size_t>(kMaxLayers));
    cpu::RayCounts counts;
    long long repaired = 0;
    for (std::size_t r; (r = next.fetch_add(1)) < markedRows.size();) {
      const int q = markedRows[r];
      const char* row = marked.data() + static_cast<std::size_t>(q) * width;
      tracer.beginRow(q, scratch);
      for (int p = 0; p < width; ++p) {
        if (!row[p]) continue;
        ++repaired;
        const cpu::LayeredPixel px = tracer.trace(p, q, scratch, counts, crossings.data());
        if (color)
          for (int c = 0; c < 4; ++c)
            color->at(p, q)[c] = static_cast<float>(
                levels > 0.0 ? std::round(std::clamp(px.color[c], 0.0, 1.0) * levels) / levels : px.color[c]);
        if (!surface) continue;
        const std::size_t i = static_cast<std::size_t>(q) * width + static_cast<std::size_t>(p);
        bool back = false;
        const glm::dvec3 normal = facingNormal(px.first.gradient, px.first.toEye, back);
        surface->depth[i] = px.crossings > 0 ? px.first.depth : nan;
        for (int a = 0; a < 3; ++a) {
          surface->position[3 * i + a] = px.crossings > 0 ? px.first.position[a] : nan;
          surface->normal[3 * i + a] = px.crossings > 0 ? normal[a] : nan;
        }
        const std::size_t layers = static_cast<std::size_t>(surface->layers);
        for (std::size_t k = 0; k < layers; ++k) {
          const bool found = static_cast<int>(k) < px.crossings;
          surface->layerDepth[i * layers + k] = found ? crossings[k].depth : nan;
          surface->layerSurface[i * layers + k] = found ? crossings[k].surface : nan;
        }
      }
    }
    const std::lock_guard<std::mutex> lock(mutex);
    stats.repaired += repaired;
    stats.undecided += counts.undecided;
    stats.touching += counts.touching;
  };
  cpu::runOnThreads(cpu::threadsFor(markedRows.size()), worker);
  stats.repairSeconds += secondsSince(t0);
}

// The colour image (rows from the top) into the colour target, as the viewer draws it.
void GpuRenderer::uploadColor(const Image& color) {
  std::vector<unsigned char> bytes(static_cast<std::size_t>(color.width) * color.height * 4);
  for (int y = 0; y < color.height; ++y)
    for (int x = 0; x < color.width; ++x)
      for (int c = 0; c < 4; ++c)
        bytes[(static_cast<std::size_t>(color.height - 1 - y) * color.width + x) * 4 + static_cast<std::size_t>(c)] =
            static_cast<unsigned char>(std::lround(std::clamp(color.at(x, y)[c], 0.0f, 1.0f) * 255.0f));
  gl::gl.BindTexture(GL_TEXTURE_2D, m_target.color.id());
  gl::gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl::gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, color.width, color.height, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
  gl::gl.BindTexture(GL_TEXTURE_2D, 0);
}

void GpuRenderer::drawCompositePasses(const RenderRequest& req, const FrustumMap& map, int width, int height,
                                      RenderStats& stats, Image* color, SurfaceBuffers* surface) {
  gl::gl.BindVertexArray(m_vao.id());
  const auto t0 = Clock::now();
  const bool nearest = nearestOnly(req);
  if (certified()) uploadClipIntervals(map, width, height);
  if (columnsOnCpu(req.degree)) uploadCompositeBands(req, width, height); // BANDED_LAYERS
  else uploadCompositeColumns(req, width);
  std::vector<char> marked(static_cast<std::size_t>(width) * height, 0);
  bool anyMarked = false;
  if (nearest) anyMarked = drawNearestPasses(req, map, width, height, marked);
  else drawComposite(req, map, width, height, -1);
  gl::gl.Finish();
  stats.gpuSeconds += secondsSince(t0);
  stats.gpuFirstUse = stats.gpuFirstUse || m_builtProgram;
  throwIfError("drawing the compositing pass");
  const auto t1 = Clock::now();
  if (certified()) {
    stats.certified = true;
    stats.certifiedInDouble = usesDouble(req.degree);
    stats.rays += static_cast<long long>(width) * height;
  }
  if (certified() && !nearest) {
    gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m_compositeFbo.id());
    markFrom(static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + (m_target.surfaceBuffers ? 3 : 1)), width, height, marked);
    anyMarked = std::find(marked.begin(), marked.end(), 1) != marked.end();
  }
  // The viewer leaves the image on the GPU; a marked pixel has to be patched in memory first.
  Image local;
  if (!color && anyMarked && !surface) {
    local = Image(width, height);
    color = &local;
  }
  if (color || surface) readBack(width, height, color, surface);
  if (surface && req.rootLayers) readRootLayers(req, map, width, height, *surface, marked);
  stats.readbackSeconds += secondsSince(t1);
  if (std::find(marked.begin(), marked.end(), 1) != marked.end())
    repairComposite(req, map, width, height, marked, color, surface, stats);
  if (color == &local) uploadColor(local);
  throwIfError("reading back the compositing pass");
}

RenderResult GpuRenderer::renderComposite(const RenderRequest& req) {
  RenderResult result;
  m_builtProgram = false;
  const FrustumMap map = runCpuStages(req, m_layerForms, result.stats, true);
  const int s = req.supersampling;
  const int width = req.width * s, height = req.height * s;
  // As on the first-root path; here too the double programs pin a crossing to 1e-4 of the depth
  // and take its normal from the column pass's coefficients over the whole depth, which zoomed
  // in is many pixels and a turned normal; float marks what it cannot decide and the CPU redoes it.
  preferFloatWhereDue(req.degree, map, height);
  const bool surfaceHere = req.surfaceBuffers && s == 1;
  const auto t0 = Clock::now();
  uploadBases(width, height, req.degree);
  ensureTarget(width, height, surfaceHere);
  ensureCompositeTarget();
  throwIfError("preparing the compositing targets");
  result.stats.uploadSeconds = secondsSince(t0);
  const auto t1 = Clock::now();
  Image big(width, height);
  drawCompositePasses(req, map, width, height, result.stats, req.readBack ? &big : nullptr,
                      surfaceHere ? &result.surface : nullptr);
  if (req.readBack && req.surfaceBuffers && s > 1) {
    uploadBases(req.width, req.height, req.degree);
    ensureTarget(req.width, req.height, true);
    ensureCompositeTarget();
    RenderStats ignored;
    drawCompositePasses(req, map, req.width, req.height, ignored, nullptr, &result.surface);
  }
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  if (req.readBack) result.color = s > 1 ? downsampleBox(big, s) : std::move(big);
  result.stats.raySeconds = secondsSince(t1);
  return result;
}

} // namespace sc
