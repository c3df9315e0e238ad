#include "render/gpu/gpu_renderer.h"

#include "core/clip_outline.h"
#include "core/column_bands.h"
#include "core/deep_bands.h"
#include "core/expr/polynomial.h"
#include "core/frustum.h"
#include "core/timing.h"
#include "render/gpu/gpu_detail.h"
#include "render/gpu/passes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sc {
namespace {

using gpu::bindTexture;
using gpu::throwIfError;

// Every degree gets its own program, compiled with the degree as the constant MAX_DEGREE: loop
// bounds become constants and, as the shaders are written, every array index too, so llvmpipe
// keeps the coefficient arrays in registers: faster frames and compiles than with the degree
// as a uniform (docs/benchmarks.md, "Behind the code").
constexpr GLuint kGBlockBinding = 0; // uniform buffer binding point of column.frag's GBlock
// root.frag's depth: 0 a certain root, 0.25 uncertain (shade.frag, drawn at 0.5 with
// GL_GREATER, runs there too, on the repaired root), 1 no root for certain (the clear value).

} // namespace

GpuPrecision parsePrecision(const std::string& name) {
  return name == "float" ? GpuPrecision::Float : name == "double" ? GpuPrecision::Double : GpuPrecision::Auto;
}

GpuRenderer::GpuRenderer(GpuPrecision precision) : m_plan(precision, false) {
  const GLubyte* renderer = gl::gl.GetString(GL_RENDERER);
  const std::string name = renderer ? reinterpret_cast<const char*>(renderer) : "";
  const bool llvmpipe = name.find("llvmpipe") != std::string::npos;
  GLint major = 0;
  gl::gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  m_doubleAvailable = major >= 4;
  // A software rasterizer runs double on the CPU's vector units at half float's lanes, and
  // the passes are bound by memory and control flow more than by arithmetic, so double costs
  // little more there. GPUs run fp64 at 1/16 to 1/64 of the float rate, so they keep float.
  m_plan = CertifiedFramePlan(precision, m_doubleAvailable && (llvmpipe || name.find("softpipe") != std::string::npos));
  if (precision == GpuPrecision::Double && !m_doubleAvailable)
    throw gl::GlError("double precision shaders need OpenGL 4.0; this context is older: use --precision float");
  m_vao = gl::VertexArray::create();
  m_columnFbo = gl::Framebuffer::create();
  gl::gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &m_maxTextureSize);
  if (gl::gl.es) // texel arrays are 2D textures of rows of kEsRowTexels there (gl/objects.h)
    m_maxBufferTexels = static_cast<int>(std::min<long long>(INT32_MAX, 1LL * gl::kEsRowTexels * m_maxTextureSize));
  else gl::gl.GetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &m_maxBufferTexels);
  gl::gl.GetIntegerv(GL_MAX_UNIFORM_BLOCK_SIZE, &m_maxUniformBlockSize);
  m_gBlock = gl::Buffer::create();
  throwIfError("creating the GPU renderer");
}

int GpuRenderer::blockTexels(int d) const {
  // G's (d+1)^2 rows of ceil((d+1)/PACK) texels.
  const int n = d + 1;
  return n * n * texelsPerRow(d);
}

bool GpuRenderer::coefficientsInUniformBlock(int d) const {
  return static_cast<long long>(blockTexels(d)) * 16 <= m_maxUniformBlockSize;
}

int GpuRenderer::coefficientArraySize(int d) const { return texelsPerRow(d) * pack(d); }

int GpuRenderer::maxDegree() const { return expr::kMaxDegree; }

// The plan's view of a request: a scene, by what it draws (the formula's values at two points:
// a pointer may be reused by the next formula; the degree and the sizes).
FrameRequest GpuRenderer::frameOf(const RenderRequest& req) const {
  FrameRequest f;
  f.frameOfSequence = req.frameOfSequence;
  f.compositing = req.compositing();
  f.degree = req.degree;
  if (certified() && req.frameOfSequence && !req.compositing())
    f.scene = {req.formula->evaluate(0.1234, -0.5678, 0.9101), req.formula->evaluate(-0.7071, 0.3183, 0.4472),
               req.degree, req.width, req.height, req.supersampling};
  return f;
}

// A view whose bands are deep even on half the depth (core/column_bands.h).
bool GpuRenderer::deepView(const FrustumMap& map, int height) const {
  return bandLeafWidth(map, height, bandRowsOf(height, defaultColumnBands(height))) < 0.5 * kDeepPiece;
}

void GpuRenderer::preferFloatWhereDue(int degree, const FrustumMap& map, int height) {
  if (m_plan.prefersFloat(degree, deepView(map, height))) m_plan.preferFloat();
}

gl::Program& GpuRenderer::program(std::map<int, gl::Program>& cache, gpu::Pass pass, int degree, bool surfaceBuffers) {
  const bool useDouble = usesDouble(degree);
  // HALVES_FIRST is the root pass's alone (the plan may change it between frames).
  const bool rootPass = pass == gpu::Pass::Root || pass == gpu::Pass::Contraction;
  const bool halves = rootPass && halvesFirst(degree);
  // DEEP_BANDS only in frames that have deep bands (uploadColumnBands): llvmpipe runs a branch's
  // body for every group of 8 pixels whatever its mask, and the deep normal check in every
  // program slowed every default view.
  const bool deep = rootPass && columnsOnCpu(degree) && m_frameDeepBands;
  const bool formulaNormals = rootPass && columnsOnCpu(degree) && !useDouble && degree >= gpu::kFormulaNormalsFrom;
  const int key = 32 * degree + (surfaceBuffers ? 1 : 0) + (useDouble ? 2 : 0) + (halves ? 4 : 0) + (deep ? 8 : 0) +
                  (formulaNormals ? 16 : 0);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  gpu::ProgramConfig config;
  config.degree = degree;
  config.coefficients = coefficientArraySize(degree); // whole texels of coefficients (T is packed by PACK)
  config.texelsPerRow = texelsPerRow(degree);
  config.blockTexels = blockTexels(degree);
  config.surfaceBuffers = surfaceBuffers;
  config.inDouble = useDouble;
  config.certified = certified();
  config.localBounds = localBounds(degree);
  config.halvesFirst = halves;
  config.deepBands = deep;
  config.normalsFromFormula = formulaNormals;
  config.gInBlock = coefficientsInUniformBlock(degree);
  m_builtProgram = true;
  gl::Program p = gpu::buildPass(pass, config);
  p.bindUniformBlock("GBlock", kGBlockBinding);
  return cache.emplace(key, std::move(p)).first->second;
}

// root.frag over the clip volume's outline (core/clip_outline.h), into roots cleared to "no
// root" and depth cleared to 1; root.frag writes depth 0 where it finds a root. Then the depth
// test for shade.frag, drawn at depth 0.5 (fullscreen.vert): GL_GREATER, no writes.
void GpuRenderer::drawRootPass(const RenderRequest& req, const FrustumMap& map, int width, int height, gpu::Pass pass) {
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_target.rootFbo.id());
  gl::gl.Viewport(0, 0, width, height);
  const float noRoot[] = {-1.0f, 0.0f, 0.0f, 0.0f}, far = 1.0f;
  gl::gl.ClearBufferfv(GL_COLOR, 0, noRoot);
  gl::gl.Enable(GL_DEPTH_TEST);
  gl::gl.DepthMask(GL_TRUE);
  gl::gl.ClearBufferfv(GL_DEPTH, 0, &far);
  gl::gl.DepthFunc(GL_ALWAYS);
  gl::Program& root =
      program(pass == gpu::Pass::Contraction ? m_contractionPrograms : m_rootPrograms, pass, req.degree, false);
  root.use();
  bindTexture(0, m_tRows, root.uniform("uT"));
  if (certified()) setCertifiedUniforms(root, map, req.degree, height);
  bindTexture(1, m_n, root.uniform("uN"));
  bindTexture(3, m_tileRanges, root.uniform("uTileRange"));
  gl::gl.Uniform1i(root.uniform("uTileSize"), m_tileSize);
  gl::gl.Uniform1i(root.uniform("uTileColumns"), m_tileColumns);
  setSurfaceUniforms(root, req, map, width, height);
  drawClipOutline(root, map);
  gl::gl.DepthMask(GL_FALSE);
  gl::gl.DepthFunc(GL_GREATER);
}

// The clip volume's outline (core/clip_outline.h) as a triangle fan through outline.vert; the
// whole viewport where there is none (clip none), nothing where it misses the image.
void GpuRenderer::drawClipOutline(gl::Program& p, const FrustumMap& map) {
  const ClipOutline outline = clipOutline(map);
  if (!outline.wholeImage && outline.vertices.empty()) return;
  std::vector<float> ndc;
  for (const glm::dvec2& uv : outline.vertices) {
    ndc.push_back(static_cast<float>(2.0 * uv.x - 1.0));
    ndc.push_back(static_cast<float>(1.0 - 2.0 * uv.y)); // v grows downward
  }
  const GLsizei count = static_cast<GLsizei>(ndc.size() / 2);
  gl::gl.Uniform1i(p.uniform("uOutlineCount"), count);
  if (count > 0) gl::gl.Uniform2fv(p.uniform("uOutline[0]"), count, ndc.data());
  gl::gl.DrawArrays(count > 0 ? GL_TRIANGLE_FAN : GL_TRIANGLES, 0, count > 0 ? count : 3);
}

// shade.frag's targets, bound and cleared to what a pixel without a root shows: the
// background, and with surface buffers a miss (depth -1) and no normal.
glm::vec4 GpuRenderer::bindClearedShadeTarget(const RenderRequest& req) {
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_target.fbo.id());
  const glm::vec4 background(req.shading.background);
  const float miss[] = {0.0f, 0.0f, 0.0f, -1.0f}, zero[] = {0.0f, 0.0f, 0.0f, 0.0f};
  gl::gl.ClearBufferfv(GL_COLOR, 0, &background.x);
  if (m_target.surfaceBuffers) {
    gl::gl.ClearBufferfv(GL_COLOR, 1, miss);
    gl::gl.ClearBufferfv(GL_COLOR, 2, zero);
  }
  return background;
}

void GpuRenderer::drawPasses(const RenderRequest& req, const FrustumMap& map, int width, int height,
                             RenderStats& stats) {
  const int n = req.degree + 1;
  const int kp = texelsPerRow(req.degree);
  gl::gl.BindVertexArray(m_vao.id());

  // Pass 1: T and T' for every image column, into buffer textures, row p after row p, for
  // the per-pixel passes. Certified float: none; uploadCertifiedStart puts the CPU's banded T into m_tRows
  // and its T' into m_tPrimeRows (core/column_bands.h).
  const auto t0 = Clock::now();
  // The time since the last lap into `seconds`. A GL pass runs asynchronously, so it is timed
  // only with pass timing, which finishes it first.
  auto lap = t0;
  const auto passDone = [&](double& seconds, bool glPass) {
    if (glPass && m_passTiming) gl::gl.Finish();
    if (!glPass || m_passTiming) seconds += secondsSince(lap);
    lap = Clock::now();
  };
  if (!columnsOnCpu(req.degree)) {
    gl::Program& column = program(m_columnPrograms, gpu::Pass::Column, req.degree, false);
    column.use();
    gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_columnFbo.id());
    gl::gl.Viewport(0, 0, n * kp, width);
    if (coefficientsInUniformBlock(req.degree))
      gl::gl.BindBufferBase(GL_UNIFORM_BUFFER, kGBlockBinding, m_gBlock.id());
    else bindTexture(0, m_g, column.uniform("uG"));
    bindTexture(1, m_m, column.uniform("uM"));
    gl::gl.DrawArrays(GL_TRIANGLES, 0, 3);
    gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m_columnFbo.id());
    gl::copyAttachment(GL_COLOR_ATTACHMENT0, n * kp, width, texelFormat(req.degree), m_tRows);
    gl::copyAttachment(GL_COLOR_ATTACHMENT1, n * kp, width, texelFormat(req.degree), m_tPrimeRows);
  }
  passDone(stats.columnPassSeconds, true);

  // Pass 2: the first root per pixel whose ray can meet the clip volume; certified: the rays
  // it could not decide, redone on the CPU.
  if (certified()) uploadCertifiedStart(map, width, height, req.degree);
  passDone(stats.boundSeconds, false);
  double contraction = 0.0; // the root pass up to its contraction, timed apart and left out of gpuSeconds
  if (m_passTiming) {
    drawRootPass(req, map, width, height, gpu::Pass::Contraction);
    passDone(contraction, true);
    stats.contractionPassSeconds += contraction;
  }
  drawRootPass(req, map, width, height, gpu::Pass::Root);
  passDone(stats.rootPassSeconds, true);
  if (certified()) {
    stats.certified = true;
    stats.certifiedInDouble = usesDouble(req.degree);
    stats.rays += static_cast<long long>(width) * height;
    if (anyMarked(req.degree)) repair(req, map, width, height, stats);
    // Only where root.frag gives such rays depths of their own: after the whole window.
    if (m_plan.countsHalves()) stats.halves = countHalves(req.degree); // the plan's endFrame weighs them
  }
  lap = Clock::now(); // the repair times itself (repairSeconds)

  // Pass 3: normal and shading where there is a root; the rest keeps the cleared values.
  const glm::vec4 background = bindClearedShadeTarget(req);
  gl::Program& shade = program(m_shadePrograms, gpu::Pass::Shade, req.degree, m_target.surfaceBuffers);
  shade.use();
  bindTexture(0, m_target.roots, shade.uniform("uRoot"));
  bindTexture(1, m_n, shade.uniform("uN"));
  bindTexture(2, m_tPrimeRows, shade.uniform("uTPrime"));
  setSurfaceUniforms(shade, req, map, width, height);
  if (certified())
    gl::gl.Uniform4f(shade.uniform("uBackground"), background.r, background.g, background.b, background.a);
  gl::gl.DrawArrays(GL_TRIANGLES, 0, 3);
  gl::gl.Disable(GL_DEPTH_TEST);
  gl::gl.DepthMask(GL_TRUE);
  // GL_TIME_ELAPSED queries return garbage on Mesa 22.3 llvmpipe, so the GPU time is the wall
  // time of the passes up to glFinish.
  gl::gl.Finish();
  passDone(stats.shadePassSeconds, true);
  stats.gpuSeconds += secondsSince(t0) - contraction;
  stats.gpuFirstUse = stats.gpuFirstUse || m_builtProgram;
  throwIfError("drawing the frustum-form passes");
}

RenderResult GpuRenderer::render(const RenderRequest& req) {
  checkRenderRequest(req);
  m_plan.beginFrame(frameOf(req));
  if (req.degree > maxDegree())
    throw GpuLimitError("degree " + std::to_string(req.degree) +
                        " exceeds what this GL driver renders correctly (up to " + std::to_string(maxDegree()) +
                        " here)");
  const int s = req.supersampling;
  const int width = req.width * s, height = req.height * s;
  if (width > m_maxTextureSize || height > m_maxTextureSize)
    throw std::invalid_argument("image of " + std::to_string(width) + "x" + std::to_string(height) +
                                " samples exceeds this GPU's texture limit " + std::to_string(m_maxTextureSize));
  const long long rowTexels = static_cast<long long>(req.degree + 1) * texelsPerRow(req.degree);
  if (rowTexels * width > m_maxBufferTexels)
    throw std::invalid_argument("image width " + std::to_string(width) + " at degree " + std::to_string(req.degree) +
                                " exceeds this GPU's texture buffer limit (" + std::to_string(m_maxBufferTexels) +
                                " texels): lower --size or --aa");
  if (req.compositing()) return renderComposite(req);
  RenderResult result;
  m_builtProgram = false;
  // Certified: G from double-double, with the stage's error measured (FrustumForm::stageError).
  const FrustumMap map = runCpuStage(req, m_form, result.stats, certified());
  preferFloatWhereDue(req.degree, map, height);

  const auto t0 = Clock::now();
  uploadBases(width, height, req.degree);
  if (!columnsOnCpu(req.degree)) uploadCoefficients(m_form, req.degree); // else no column pass reads G
  const bool surfaceHere = req.surfaceBuffers && s == 1;
  ensureTarget(width, height, surfaceHere);
  throwIfError("uploading G");
  result.stats.uploadSeconds = secondsSince(t0);
  uploadTileRanges(req, width, height, result.stats);

  const auto t1 = Clock::now();
  drawPasses(req, map, width, height, result.stats);
  m_plan.endFrame({result.stats.repaired, result.stats.halves, width, height});
  if (!req.readBack) {
    gl::gl.BindFramebuffer(GL_FRAMEBUFFER, 0); // leave the caller's default framebuffer bound
    result.stats.raySeconds = secondsSince(t1);
    return result;
  }
  Image big(width, height);
  const auto t2 = Clock::now();
  readBack(width, height, &big, surfaceHere ? &result.surface : nullptr);
  result.stats.readbackSeconds = secondsSince(t2);
  if (req.surfaceBuffers && s > 1) {
    // The surface buffers at one sample per pixel center.
    uploadBases(req.width, req.height, req.degree);
    ensureTarget(req.width, req.height, true);
    RenderStats ignored;
    uploadTileRanges(req, req.width, req.height, ignored);
    drawPasses(req, map, req.width, req.height, ignored);
    readBack(req.width, req.height, nullptr, &result.surface);
  }
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  result.color = s > 1 ? downsampleBox(big, s) : std::move(big);
  if (req.surfaceBuffers)
    for (double depth : result.surface.depth) result.stats.hits += !std::isnan(depth);
  result.stats.raySeconds = secondsSince(t1);
  return result;
}

} // namespace sc
