// The GPU renderer's data on the GPU: the bases M and N and the targets (rebuilt when the size
// or degree changes), G every frame, and the certified path's bound B.
#include "render/gpu/gpu_renderer.h"

#include "render/gpu/gpu_detail.h"

#include "core/column_bands.h"
#include "core/tile_ranges.h"
#include "core/timing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace sc {
namespace {

using gpu::Words;

// Texel (i, p): value and derivative, in words 0 and 2 (float) or 0-1 and 2-3 (double).
Words interleave(const PixelBasis& b, bool inDouble) {
  Words out(b.value.size() * 4, 0u);
  for (std::size_t i = 0; i < b.value.size(); ++i) {
    (inDouble ? gpu::putDouble : gpu::putFloat)(&out[4 * i], b.value[i]);
    (inDouble ? gpu::putDouble : gpu::putFloat)(&out[4 * i + 2], b.derivative[i]);
  }
  return out;
}

// g_ijk as texels (row i (d+1) + j, texel m = k / packing), as lib/precision.glsl reads them:
// four floats, or two doubles.
Words packCoefficients(const std::vector<double>& g, int n, int packing) {
  const int kp = (n + packing - 1) / packing;
  Words out(static_cast<std::size_t>(n) * n * kp * 4, 0u);
  for (int row = 0; row < n * n; ++row)
    for (int k = 0; k < n; ++k) {
      std::uint32_t* texel = out.data() + (static_cast<std::size_t>(row) * kp + k / packing) * 4;
      const double v = g[static_cast<std::size_t>(row) * n + k];
      if (packing == 4) gpu::putFloat(texel + k % 4, v);
      else gpu::putDouble(texel + 2 * (k % 2), v);
    }
  return out;
}

// sum_jk = Σ_i m_i x_ijk over one column's weights m (the (d+1)^2 entries of sum, j-major).
void columnSums(const double* m, const double* x, int n, double* sum) {
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  std::fill_n(sum, nn, 0.0);
  for (int i = 0; i < n; ++i) {
    const double* xi = x + static_cast<std::size_t>(i) * nn;
    for (std::size_t jk = 0; jk < nn; ++jk) sum[jk] += m[i] * xi[jk];
  }
}

// Column p's bound texels from its sums B_pjk = b[j n + k], rounded up to float
// (lib/contract.glsl's layouts, KB = ceil(n / 4)): per coefficient, texel (p n + j) KB + m holds
// k = 4m .. 4m+3; else texel p KB + m holds max_k B_pjk for j = 4m .. 4m+3.
void storeBoundColumn(const double* b, int n, int p, bool perCoefficient, float* into) {
  const std::size_t kb = static_cast<std::size_t>(n + 3) / 4;
  for (int j = 0; j < n; ++j) {
    const double* row = b + static_cast<std::size_t>(j) * n;
    if (!perCoefficient) {
      into[static_cast<std::size_t>(p) * kb * 4 + static_cast<std::size_t>(j)] =
          static_cast<float>(*std::max_element(row, row + n) * kFloatRoundUp);
      continue;
    }
    float* out = into + (static_cast<std::size_t>(p) * n + static_cast<std::size_t>(j)) * kb * 4;
    for (int k = 0; k < n; ++k) out[k] = static_cast<float>(row[k] * kFloatRoundUp);
  }
}

// Threads for computeColumnBands: (2 bands + 2) W (d+1)^3 multiply-adds, on threads from a
// million (a thread's start costs about as much as 50 µs of them).
int columnBandThreads(int width, int degree, int bands) {
  const double n = degree + 1.0, work = (2.0 * bands + 2.0) * width * n * n * n;
  return work < 1e6 ? 1 : static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
}

void uploadFloats(gl::BufferTexture& to, GLenum format, const std::vector<float>& values) {
  gl::uploadBufferTexture(to, format, values.size() * sizeof(float), values.data());
}

} // namespace

void GpuRenderer::uploadBases(int width, int height, int degree) {
  if (width == m_basisWidth && height == m_basisHeight && degree == m_basisDegree &&
      usesDouble(degree) == m_basisDouble)
    return;
  const int n = degree + 1;
  const GLenum format = texelFormat(degree);
  const Words m = interleave(makePixelBasis(width, degree), usesDouble(degree));
  const Words nb = interleave(makePixelBasis(height, degree), usesDouble(degree));
  m_m = gl::makeBufferTexture(format, m.size() * sizeof(std::uint32_t), m.data());
  m_n = gl::makeBufferTexture(format, nb.size() * sizeof(std::uint32_t), nb.data());
  const int kp = texelsPerRow(degree);
  m_t = gl::makeWordTexture(format, n * kp, width, nullptr);
  m_tPrime = gl::makeWordTexture(format, n * kp, width, nullptr);
  const std::size_t tBytes = static_cast<std::size_t>(n) * kp * width * 16;
  m_tRows = gl::makeBufferTexture(format, tBytes, nullptr);
  m_tPrimeRows = gl::makeBufferTexture(format, tBytes, nullptr);
  m_g = gl::makeBufferTexture(format, static_cast<std::size_t>(n) * n * kp * 16, nullptr);
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_columnFbo.id());
  gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, m_t.id(), 0);
  gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, m_tPrime.id(), 0);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  gl::gl.DrawBuffers(2, buffers);
  if (gl::gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw gl::GlError("the column-pass framebuffer is incomplete (RGBA32F or RGBA32UI targets unsupported?)");
  m_basisWidth = width;
  m_basisHeight = height;
  m_basisDegree = degree;
  m_basisDouble = usesDouble(degree);
}

// Color only: one RGBA8 target. With surface buffers: color, position and normal in RGBA32F.
void GpuRenderer::ensureTarget(int width, int height, bool surfaceBuffers) {
  if (m_target.width == width && m_target.height == height && m_target.surfaceBuffers == surfaceBuffers) return;
  m_target = Target{};
  ++m_targetGeneration;
  m_target.fbo = gl::Framebuffer::create();
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_target.fbo.id());
  if (surfaceBuffers) {
    m_target.color = gl::makeFloatTexture(GL_RGBA32F, width, height, nullptr);
    m_target.position = gl::makeFloatTexture(GL_RGBA32F, width, height, nullptr);
    m_target.normal = gl::makeFloatTexture(GL_RGBA32F, width, height, nullptr);
  } else {
    m_target.color = gl::makeColorTexture(width, height);
  }
  m_target.depth = gl::makeFloatTexture(GL_DEPTH_COMPONENT32F, width, height, nullptr);
  const gl::Texture* textures[] = {&m_target.color, &m_target.position, &m_target.normal};
  const GLsizei count = surfaceBuffers ? 3 : 1;
  for (GLsizei i = 0; i < count; ++i)
    gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i), GL_TEXTURE_2D,
                                textures[i]->id(), 0);
  gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, m_target.depth.id(), 0);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  gl::gl.DrawBuffers(count, buffers);
  if (gl::gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw gl::GlError("the surface framebuffer is incomplete (RGBA32F targets unsupported?)");
  // The roots share the depth buffer: root.frag writes the mask shade.frag is tested against.
  m_target.roots = gl::makeFloatTexture(GL_RGBA32F, width, height, nullptr);
  m_target.rootFbo = gl::Framebuffer::create();
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_target.rootFbo.id());
  gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, m_target.roots.id(), 0);
  gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, m_target.depth.id(), 0);
  gl::gl.DrawBuffers(1, buffers);
  if (gl::gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw gl::GlError("the root framebuffer is incomplete (RGBA32F or 32-bit float depth targets unsupported?)");
  m_target.width = width;
  m_target.height = height;
  m_target.surfaceBuffers = surfaceBuffers;
}

// G to the column pass: the uniform block (zero-padded to the size its program declares) or
// the buffer texture.
void GpuRenderer::uploadCoefficients(const FrustumForm& form, int degree) {
  const int n = degree + 1;
  Words g = packCoefficients(form.coefficients(), n, pack(degree));
  if (coefficientsInUniformBlock(degree)) {
    g.resize(static_cast<std::size_t>(blockTexels(degree)) * 4, 0u);
    gl::gl.BindBuffer(GL_UNIFORM_BUFFER, m_gBlock.id());
    gl::gl.BufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(g.size() * sizeof(std::uint32_t)), g.data(),
                      GL_DYNAMIC_DRAW);
    gl::gl.BindBuffer(GL_UNIFORM_BUFFER, 0);
    return;
  }
  gl::uploadBufferTexture(m_g, texelFormat(degree), g.size() * sizeof(std::uint32_t), g.data());
}

// B_pjk = Σ_i M_pi |g_ijk| for every image column p, in double: W (d+1)^3 multiply-adds; with a
// bound per coefficient (localBounds) texel (p (d+1) + j) KB + m holds k = 4m .. 4m+3,
// KB = ceil((d+1)/4), else texel p KB + m holds
// max_k B_pjk for j = 4m .. 4m+3 (lib/contract.glsl's boundContract).
// Certified float (columnsOnCpu): the banded columns instead (uploadColumnBands): T, T', their
// scales, windows and bases. Both: every pixel's clip interval (uploadClipIntervals). So this is
// everything the certified root pass starts from.
void GpuRenderer::uploadCertifiedStart(const FrustumMap& map, int width, int height, int degree) {
  uploadClipIntervals(map, width, height);
  if (columnsOnCpu(degree)) {
    uploadColumnBands(map, width, height, degree);
    return;
  }
  m_boundValues.assign(boundFloats(width, degree), 0.0f);
  computeBound(m_form, width, degree, m_boundValues.data());
  uploadBoundValues();
}

// The certified passes' uClip: every pixel's clip interval in double, rounded to float
// (lib/frustum.glsl's pixelClipInterval; core/column_bands.h says why).
void GpuRenderer::uploadClipIntervals(const FrustumMap& map, int width, int height) {
  computeClipIntervals(map, width, height, m_clipValues);
  uploadFloats(m_clip, GL_RG32F, m_clipValues);
}

// Certified float: T by column and band of rows into m_tRows, T' into m_tPrimeRows, the bands'
// scales m^b into uBound (or T's padding), their windows and their rows' local basis into
// uBandWindow and uBandN (core/column_bands.h).
void GpuRenderer::uploadColumnBands(const FrustumMap& map, int width, int height, int degree) {
  const int bands = defaultColumnBands(height), threads = columnBandThreads(width, degree, bands);
  const int bandRows = bandRowsOf(height, bands);
  // Deep bands only with a bound per coefficient (in float, every degree): with one bound for all, root.frag
  // searches the whole window alone and cannot certify a deep band's normals (it would mark them all).
  const std::vector<DoubleDouble>& extended = m_form.extendedCoefficients();
  const BandDepthSearch search{m_form.stageError(), localBounds(degree) ? bandLeafWidth(map, height, bandRows) : 0.0,
                               m_form.largestCoefficient(), extended.empty() ? nullptr : &extended};
  computeColumnBands(m_form.coefficients(), degree, m_clipValues, width, height, bands, threads, m_columnBands, search);
  uploadFloats(m_tRows, GL_RGBA32F, m_columnBands.t);
  uploadFloats(m_tPrimeRows, GL_RGBA32F, m_columnBands.tPrime);
  uploadFloats(m_bandWindow, GL_RGBA32F, m_columnBands.window);
  // The deep bands' T' only where there may be some (else it would be T's megabytes again a
  // frame); their layout has kDeepBandWindows windows a band.
  m_frameDeepBands = m_columnBands.windowsPerBand > kBandWindows;
  if (m_frameDeepBands) {
    uploadFloats(m_bandTPrime, GL_RGBA32F, m_columnBands.tPrimeBands);
    uploadFloats(m_bandTV, GL_RGBA32F, m_columnBands.tVBands);
  } else if (m_bandTPrime.texture.id() == 0) {
    uploadFloats(m_bandTPrime, GL_RGBA32F, std::vector<float>(4, 0.0f));
    uploadFloats(m_bandTV, GL_RGBA32F, std::vector<float>(4, 0.0f));
  }
  uploadFloats(m_bandBasis, GL_RGBA32F, m_columnBands.basis);
  // The scales as texels of their own only where T has no padding to carry them (SCALE_IN_T).
  if (!scaleInPadding(degree)) uploadFloats(m_bound, GL_RGBA32F, m_columnBands.scale);
}

// Certified float over several surfaces (composite.frag's and nearest.frag's BANDED_LAYERS):
// each surface's banded columns as uploadColumnBands makes them for one surface, without deep
// bands (lib/band_halves.glsl searches a crossing over the band window and its halves); their
// T, windows, scales and T' surface after surface. Why: from the column pass's T, over all rows and the whole depth, float left the CPU
// a third of the rays of a translucent Endraß or Sarti (docs/benchmarks.md). The rows' local
// basis is the same for every surface.
void GpuRenderer::uploadCompositeBands(const RenderRequest& req, int width, int height) {
  const int degree = req.degree, bands = defaultColumnBands(height), threads = columnBandThreads(width, degree, bands);
  std::vector<float> t, window, scale, tPrime;
  for (std::size_t s = 0; s < req.surfaces.size(); ++s) {
    const FrustumForm& form = m_layerForms[s];
    const std::vector<DoubleDouble>& extended = form.extendedCoefficients();
    const BandDepthSearch search{form.stageError(), 0.0, form.largestCoefficient(),
                                 extended.empty() ? nullptr : &extended};
    ColumnBands& b = m_layerBands;
    computeColumnBands(form.coefficients(), degree, m_clipValues, width, height, bands, threads, b, search);
    t.insert(t.end(), b.t.begin(), b.t.end());
    window.insert(window.end(), b.window.begin(), b.window.end());
    scale.insert(scale.end(), b.scale.begin(), b.scale.end());
    tPrime.insert(tPrime.end(), b.tPrime.begin(), b.tPrime.end());
  }
  uploadFloats(m_layerBandT, GL_RGBA32F, t);
  uploadFloats(m_layerBandWindow, GL_RGBA32F, window);
  uploadFloats(m_layerBandTPrime, GL_RGBA32F, tPrime);
  uploadFloats(m_layerBandScale, GL_RGBA32F, scaleInPadding(degree) ? std::vector<float>(4, 0.0f) : scale);
  uploadFloats(m_bandBasis, GL_RGBA32F, m_layerBands.basis);
}

std::size_t GpuRenderer::boundFloats(int width, int degree) const {
  const int n = degree + 1, kb = (n + 3) / 4;
  return static_cast<std::size_t>(width) * (localBounds(degree) ? n : 1) * kb * 4;
}

// B of one form into `into` (boundFloats(width, degree) floats).
void GpuRenderer::computeBound(const FrustumForm& form, int width, int degree, float* into) {
  const int n = degree + 1;
  if (m_boundBasis.count != width || m_boundBasis.degree != degree) m_boundBasis = makePixelBasis(width, degree);
  const std::vector<double> absG = absoluteValues(form.coefficients());
  std::vector<double> acc(static_cast<std::size_t>(n) * n);
  for (int p = 0; p < width; ++p) {
    columnSums(m_boundBasis.row(p), absG.data(), n, acc.data());
    storeBoundColumn(acc.data(), n, p, localBounds(degree), into);
  }
}

// m_boundValues into root.frag's (or composite.frag's) uBound.
void GpuRenderer::uploadBoundValues() { uploadFloats(m_bound, GL_RGBA32F, m_boundValues); }

// Per screen tile, the w-interval that holds every root of its rays (core/tile_ranges.h), as
// floats rounded outward (texel (q / size) columns + p / size of root.frag's uTileRange); an
// empty tile as (2, -1). Off (tileSize -1): one tile [0, 1] of unbounded size, uploaded once.
void GpuRenderer::uploadTileRanges(const RenderRequest& req, int width, int height, RenderStats& stats) {
  constexpr int kNoTiles = std::numeric_limits<int>::max(); // q / kNoTiles = 0 at every size
  if (req.tileSize < 0) {
    if (m_tileSize != kNoTiles) {
      m_tileValues.assign({0.0f, 1.0f});
      uploadTileValues();
      m_tileSize = kNoTiles;
      m_tileColumns = 1;
    }
    stats.tileSize = 0;
    stats.emptyTiles = 0.0;
    return;
  }
  const auto t0 = Clock::now();
  const int size = req.tileSize > 0 ? req.tileSize : defaultTileSize(req.degree);
  const TileRanges tiles = computeTileRanges(m_form, width, height, size, tileRangeError(m_form));
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  m_tileValues.resize(tiles.range.size() * 2);
  for (std::size_t i = 0; i < tiles.range.size(); ++i) {
    const TileRange& r = tiles.range[i];
    float lo = 2.0f, hi = -1.0f;
    if (!r.empty()) {
      lo = static_cast<float>(r.lo);
      hi = static_cast<float>(r.hi);
      if (static_cast<double>(lo) > r.lo) lo = std::nextafter(lo, -kInfinity);
      if (static_cast<double>(hi) < r.hi) hi = std::nextafter(hi, kInfinity);
    }
    m_tileValues[2 * i] = lo;
    m_tileValues[2 * i + 1] = hi;
  }
  uploadTileValues();
  m_tileSize = tiles.tileSize;
  m_tileColumns = tiles.columns;
  stats.tileSeconds += secondsSince(t0);
  stats.tileSize = tiles.tileSize;
  stats.emptyTiles = tiles.emptyFraction();
}

// m_tileValues into root.frag's uTileRange (made anew when its size changes).
void GpuRenderer::uploadTileValues() { uploadFloats(m_tileRanges, GL_RG32F, m_tileValues); }

} // namespace sc
