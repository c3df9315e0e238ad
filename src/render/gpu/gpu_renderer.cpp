#include "render/gpu/gpu_renderer.h"

#include "core/clip_outline.h"
#include "core/frustum.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace sc {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Root finding in float: w to 1e-6 (world error ~1e-6 of the depth range). Coefficients are
// compared with exact zero only: in float the ray coefficients of a high-degree surface carry
// noise of ~1e-6 of max|c|, and a zero band of that width turns every region where f merely
// comes close to 0 into a hit (measured: 30% of Endraß's pixels), while exact signs keep the
// hit/miss agreement with the double-precision CPU renderer at >= 99.4% on the gallery.
constexpr float kTolerance = 1e-6f;
constexpr int kMaxSteps = 64;
// Every degree gets its own program, compiled with the degree as the constant MAX_DEGREE: loop
// bounds become constants and, as the shaders are written, every array index too, so llvmpipe
// keeps the coefficient arrays in registers. Measured on llvmpipe at 512x512 against programs
// shared by degree buckets with the degree as a uniform (x^d+y^d+z^d+xyz-1): frames 2-3x faster
// (d = 13 158 vs 398 ms, 20 273 vs 742 ms, 24 579 vs 1201 ms, 29 527 vs 1770 ms) and a fresh
// compile 0.35-1.2 s instead of 5-11 s; the runtime-degree code was removed since.
// Vertices of the clip outline (core/clip_outline.h): a sphere's polygon, a box's hull (<= 8).
constexpr int kMaxOutline = std::max(kClipOutlineSides, 8);
constexpr GLuint kGBlockBinding = 0; // uniform buffer binding point of column.frag's GBlock
// Certified float: δ, the width in w within which a certain root is pinned (1e-4 of the clip
// depth range, ~2.6e-4 R for a clip sphere of radius R: well inside the 1e-3 R the tests ask).
constexpr float kPositionWidth = 1e-4f;
// root.frag's depth: 0 a certain root, 0.25 uncertain (shade.frag, drawn at 0.5 with
// GL_GREATER, runs there too, on the repaired root), 1 no root for certain (the clear value).

// Texture and uniform-block data as 32-bit words: floats in float precision; in double each
// value as the two words packDouble2x32 takes, least significant first (exact, and the
// shaders need no conversion: see shaders/lib/precision.glsl).
using Words = std::vector<std::uint32_t>;

void putFloat(std::uint32_t* word, double v) { word[0] = std::bit_cast<std::uint32_t>(static_cast<float>(v)); }

void putDouble(std::uint32_t* word, double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  word[0] = static_cast<std::uint32_t>(bits);
  word[1] = static_cast<std::uint32_t>(bits >> 32);
}

// Texel (i, p): value and derivative, in words 0 and 2 (float) or 0-1 and 2-3 (double).
Words interleave(const PixelBasis& b, bool inDouble) {
  Words out(b.value.size() * 4, 0u);
  for (std::size_t i = 0; i < b.value.size(); ++i) {
    (inDouble ? putDouble : putFloat)(&out[4 * i], b.value[i]);
    (inDouble ? putDouble : putFloat)(&out[4 * i + 2], b.derivative[i]);
  }
  return out;
}

void bindTexture(int unit, const gl::Texture& t, GLint location, GLenum target = GL_TEXTURE_2D) {
  gl::gl.ActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
  gl::gl.BindTexture(target, t.id());
  gl::gl.Uniform1i(location, unit);
}

void bindTexture(int unit, const gl::BufferTexture& t, GLint location) {
  bindTexture(unit, t.texture, location, GL_TEXTURE_BUFFER);
}

void setVec3(gl::Program& p, const char* name, const glm::dvec3& v) {
  gl::gl.Uniform3f(p.uniform(name), static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
}

void setMaterial(gl::Program& p, const std::string& prefix, const Material& m) {
  setVec3(p, (prefix + ".color").c_str(), m.color);
  gl::gl.Uniform1f(p.uniform((prefix + ".ambient").c_str()), static_cast<float>(m.ambient));
  gl::gl.Uniform1f(p.uniform((prefix + ".diffuse").c_str()), static_cast<float>(m.diffuse));
  gl::gl.Uniform1f(p.uniform((prefix + ".specular").c_str()), static_cast<float>(m.specular));
  gl::gl.Uniform1f(p.uniform((prefix + ".shininess").c_str()), static_cast<float>(m.shininess));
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
      if (packing == 4) putFloat(texel + k % 4, v);
      else putDouble(texel + 2 * (k % 2), v);
    }
  return out;
}

void throwIfError(const char* step) {
  const std::string e = gl::checkError(step);
  if (!e.empty()) throw gl::GlError(e);
}

} // namespace

GpuPrecision parsePrecision(const std::string& name) {
  return name == "float" ? GpuPrecision::Float : name == "double" ? GpuPrecision::Double : GpuPrecision::Auto;
}

GpuRenderer::GpuRenderer(GpuPrecision precision) : m_precision(precision) {
  const GLubyte* renderer = gl::gl.GetString(GL_RENDERER);
  const std::string name = renderer ? reinterpret_cast<const char*>(renderer) : "";
  const bool llvmpipe = name.find("llvmpipe") != std::string::npos;
  // Mesa 22.3's llvmpipe draws wrong images from degree 33 on, in float and in double: an
  // empty image in double, a shrunken blob in float (x^34+y^34+z^34-1 at 64x64: 730 pixels
  // covered against the CPU's 1354; degree 32: 1344 against 1344 in double). Not the array
  // size (degree 32 and 33 both have 34-entry arrays in double): the loops over the
  // coefficients then run 33+ times, past NIR's unroll limit of 32 iterations. Not that alone,
  // though: a bare shader with 33..41-entry arrays filled, shifted and summed in such loops
  // (through functions with out and inout arrays) computes the right values, so the trigger in
  // the frustum-form programs is not isolated yet and there is no minimal reproducer.
  if (llvmpipe) m_maxDriverDegree = 32;
  GLint major = 0;
  gl::gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  m_doubleAvailable = major >= 4;
  // A software rasterizer runs double on the CPU's vector units at half float's lanes, and
  // the passes are bound by memory and control flow more than by arithmetic: measured on
  // llvmpipe at 512x512, plain double 78 ms against float 75 (Endraß), 142 against 112
  // (Sarti). GPUs run fp64 at 1/16 to 1/64 of the float rate, so they keep float.
  m_fastDouble = m_doubleAvailable && (llvmpipe || name.find("softpipe") != std::string::npos);
  if (precision == GpuPrecision::Double && !m_doubleAvailable)
    throw gl::GlError("double precision shaders need OpenGL 4.0; this context is older: use --precision float");
  m_vao = gl::VertexArray::create();
  m_columnFbo = gl::Framebuffer::create();
  gl::gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &m_maxTextureSize);
  gl::gl.GetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &m_maxBufferTexels);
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

int GpuRenderer::coefficientArraySize(int d) const {
  return texelsPerRow(d) * pack(d);
}

int GpuRenderer::maxDegree() const {
  return m_maxDriverDegree;
}

bool GpuRenderer::usesDouble(int d) const {
  switch (m_precision) {
  case GpuPrecision::Float: return false;
  case GpuPrecision::Double: return true;
  case GpuPrecision::Auto: break;
  }
  (void)d;
  return m_fastDouble; // certified in double where fp64 costs no more than float
}

gl::Program& GpuRenderer::program(std::map<int, gl::Program>& cache, const char* fragment, int degree, bool surfaceBuffers) {
  const bool useDouble = usesDouble(degree);
  const int key = 4 * degree + (surfaceBuffers ? 1 : 0) + (useDouble ? 2 : 0);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  // Arrays hold whole texels of coefficients (T is packed by PACK).
  const int coeffs = coefficientArraySize(degree);
  const gl::Defines defines{{"MAX_DEGREE", std::to_string(degree)},
                            {"MAX_COEFFS", std::to_string(coeffs)},
                            {"SURFACE_BUFFERS", surfaceBuffers ? "1" : "0"},
                            {"REAL_IS_DOUBLE", useDouble ? "1" : "0"},
                            {"CERTIFIED", certified() ? "1" : "0"},
                            {"G_IN_BLOCK", coefficientsInUniformBlock(degree) ? "1" : "0"},
                            {"G_TEXELS", std::to_string(blockTexels(degree))},
                            {"MAX_OUTLINE", std::to_string(kMaxOutline)}};
  std::vector<std::string> files{"lib/precision.glsl"};
  const std::string name = fragment;
  if (name == "root.frag") {
    for (const char* f : {"lib/bernstein.glsl", "lib/root_finder.glsl", "lib/certified_root.glsl", "lib/frustum.glsl", "lib/contract.glsl"})
      files.emplace_back(f);
  } else if (name == "shade.frag") {
    for (const char* f : {"lib/bernstein.glsl", "lib/frustum.glsl", "lib/shading.glsl", "lib/contract.glsl"}) files.emplace_back(f);
  }
  files.emplace_back(fragment);
  const char* vertex = name == "root.frag" ? "outline.vert" : "fullscreen.vert";
  m_builtProgram = true;
  gl::Program p = gl::Program::build({{GL_VERTEX_SHADER, {vertex}}, {GL_FRAGMENT_SHADER, files}}, defines,
                                     useDouble ? gl::kGlslVersionDouble : gl::kGlslVersion);
  p.bindUniformBlock("GBlock", kGBlockBinding);
  return cache.emplace(key, std::move(p)).first->second;
}

// root.frag over the clip volume's outline (core/clip_outline.h), into roots cleared to "no
// root" and depth cleared to 1; root.frag writes depth 0 where it finds a root. Then the depth
// test for shade.frag, drawn at depth 0.5 (fullscreen.vert): GL_GREATER, no writes.
void GpuRenderer::drawRootPass(const RenderRequest& req, const FrustumMap& map, int width, int height) {
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_target.rootFbo.id());
  gl::gl.Viewport(0, 0, width, height);
  const float noRoot[] = {-1.0f, 0.0f, 0.0f, 0.0f}, far = 1.0f;
  gl::gl.ClearBufferfv(GL_COLOR, 0, noRoot);
  gl::gl.Enable(GL_DEPTH_TEST);
  gl::gl.DepthMask(GL_TRUE);
  gl::gl.ClearBufferfv(GL_DEPTH, 0, &far);
  gl::gl.DepthFunc(GL_ALWAYS);
  gl::Program& root = program(m_rootPrograms, "root.frag", req.degree, false);
  root.use();
  bindTexture(0, m_tRows, root.uniform("uT"));
  if (certified()) {
    bindTexture(2, m_bound, root.uniform("uBound"));
    // E_0 = (2d + 12) u Σ_j N_qj B_pj + E_G, and 1e-5 for the float rounding of B and of the
    // sum ((d + 1) u <= 2.5e-6): shaders/README.md, "Certified float". E_G: the CPU stage's
    // error (FrustumForm::stageError), rounded up to float.
    const double u = usesDouble(req.degree) ? 0x1p-53 : 0x1p-24;
    const double unit = (2.0 * req.degree + 12.0) * u * (1.0 + 1e-5);
    gl::gl.Uniform1f(root.uniform("uBoundUnit"), static_cast<float>(unit));
    gl::gl.Uniform1f(root.uniform("uStageBound"), static_cast<float>(std::min(m_form.stageError() * (1.0 + 1e-5), 3e38)));
    gl::gl.Uniform1f(root.uniform("uPositionWidth"), kPositionWidth);
  }
  bindTexture(1, m_n, root.uniform("uN"));
  setSurfaceUniforms(root, req, map, width, height);
  std::vector<float> ndc;
  for (const glm::dvec2& uv : clipOutline(map)) {
    ndc.push_back(static_cast<float>(2.0 * uv.x - 1.0));
    ndc.push_back(static_cast<float>(1.0 - 2.0 * uv.y)); // v grows downward
  }
  const GLsizei count = static_cast<GLsizei>(ndc.size() / 2);
  gl::gl.Uniform1i(root.uniform("uOutlineCount"), count);
  if (count > 0) gl::gl.Uniform2fv(root.uniform("uOutline[0]"), count, ndc.data());
  gl::gl.DrawArrays(count > 0 ? GL_TRIANGLE_FAN : GL_TRIANGLES, 0, count > 0 ? count : 3);
  gl::gl.DepthMask(GL_FALSE);
  gl::gl.DepthFunc(GL_GREATER);
}

void GpuRenderer::uploadBases(int width, int height, int degree) {
  if (width == m_basisWidth && height == m_basisHeight && degree == m_basisDegree) return;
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
}

// Color only: one RGBA8 target. With surface buffers: color, position and normal in RGBA32F.
void GpuRenderer::ensureTarget(int width, int height, bool surfaceBuffers) {
  if (m_target.width == width && m_target.height == height && m_target.surfaceBuffers == surfaceBuffers) return;
  m_target = Target{};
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
    gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i), GL_TEXTURE_2D, textures[i]->id(), 0);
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

void GpuRenderer::setSurfaceUniforms(gl::Program& p, const RenderRequest& req, const FrustumMap& map, int width, int height) {
  setVec3(p, "uEye", map.eye());
  setVec3(p, "uRight", map.right());
  setVec3(p, "uUp", map.up());
  setVec3(p, "uForward", map.forward());
  gl::gl.Uniform2f(p.uniform("uNearFar"), static_cast<float>(map.nearDistance()), static_cast<float>(map.farDistance()));
  gl::gl.Uniform2f(p.uniform("uNearHalf"), static_cast<float>(map.nearHalfWidth()), static_cast<float>(map.nearHalfHeight()));
  gl::gl.Uniform2f(p.uniform("uFarHalf"), static_cast<float>(map.farHalfWidth()), static_cast<float>(map.farHalfHeight()));
  gl::gl.Uniform1i(p.uniform("uPerspective"), map.perspective() ? 1 : 0);
  const ClipVolume& clip = map.clip();
  gl::gl.Uniform1i(p.uniform("uClipShape"), clip.shape == ClipShape::Sphere ? 0 : clip.shape == ClipShape::Box ? 1 : 2);
  setVec3(p, "uClipCenter", clip.center);
  gl::gl.Uniform1f(p.uniform("uClipRadius"), static_cast<float>(clip.radius));
  setVec3(p, "uClipHalfExtent", clip.halfExtent);
  gl::gl.Uniform2i(p.uniform("uImageSize"), width, height);
  gl::gl.Uniform1f(p.uniform("uTolerance"), kTolerance);
  gl::gl.Uniform1f(p.uniform("uZeroRelative"), 0.0f);
  gl::gl.Uniform1i(p.uniform("uMaxSteps"), kMaxSteps);
  setMaterial(p, "uFront", req.shading.front);
  setMaterial(p, "uBack", req.shading.back);
  const int lights = std::min<int>(8, static_cast<int>(req.shading.lights.size()));
  gl::gl.Uniform1i(p.uniform("uLightCount"), lights);
  std::vector<float> dirs, colors;
  for (int i = 0; i < lights; ++i) {
    const Light& l = req.shading.lights[static_cast<std::size_t>(i)];
    // Camera space -> world, as in core/shading.cpp.
    const glm::dvec3 w = glm::normalize(l.direction.x * map.right() + l.direction.y * map.up() - l.direction.z * map.forward());
    for (int a = 0; a < 3; ++a) {
      dirs.push_back(static_cast<float>(w[a]));
      colors.push_back(static_cast<float>(l.color[a]));
    }
  }
  if (lights > 0) {
    gl::gl.Uniform3fv(p.uniform("uLightDirection[0]"), lights, dirs.data());
    gl::gl.Uniform3fv(p.uniform("uLightColor[0]"), lights, colors.data());
  }
}

void GpuRenderer::drawPasses(const RenderRequest& req, const FrustumMap& map, int width, int height, RenderStats& stats) {
  const int n = req.degree + 1;
  const int kp = texelsPerRow(req.degree);
  gl::gl.BindVertexArray(m_vao.id());

  // Pass 1: T for every image column.
  gl::Program& column = program(m_columnPrograms, "column.frag", req.degree, false);
  column.use();
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_columnFbo.id());
  gl::gl.Viewport(0, 0, n * kp, width);
  if (coefficientsInUniformBlock(req.degree)) gl::gl.BindBufferBase(GL_UNIFORM_BUFFER, kGBlockBinding, m_gBlock.id());
  else bindTexture(0, m_g, column.uniform("uG"));
  bindTexture(1, m_m, column.uniform("uM"));
  const auto t0 = Clock::now();
  gl::gl.DrawArrays(GL_TRIANGLES, 0, 3);
  // T and T' into buffer textures, row p after row p, for the per-pixel passes.
  gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m_columnFbo.id());
  gl::copyAttachment(GL_COLOR_ATTACHMENT0, n * kp, width, texelFormat(req.degree), m_tRows);
  gl::copyAttachment(GL_COLOR_ATTACHMENT1, n * kp, width, texelFormat(req.degree), m_tPrimeRows);

  // Pass 2: the first root per pixel whose ray can meet the clip volume; certified: the rays
  // it could not decide, redone on the CPU.
  if (certified()) uploadBound(width, req.degree);
  drawRootPass(req, map, width, height);
  if (certified()) {
    stats.certified = true;
    stats.rays += static_cast<long long>(width) * height;
    if (anyMarked(req.degree)) repair(req, map, width, height, stats);
  }

  // Pass 3: normal and shading where there is a root; the rest keeps the cleared values.
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, m_target.fbo.id());
  const glm::vec4 background(req.shading.background);
  const float miss[] = {0.0f, 0.0f, 0.0f, -1.0f}, zero[] = {0.0f, 0.0f, 0.0f, 0.0f};
  gl::gl.ClearBufferfv(GL_COLOR, 0, &background.x);
  if (m_target.surfaceBuffers) {
    gl::gl.ClearBufferfv(GL_COLOR, 1, miss);
    gl::gl.ClearBufferfv(GL_COLOR, 2, zero);
  }
  gl::Program& shade = program(m_shadePrograms, "shade.frag", req.degree, m_target.surfaceBuffers);
  shade.use();
  bindTexture(0, m_target.roots, shade.uniform("uRoot"));
  bindTexture(1, m_n, shade.uniform("uN"));
  bindTexture(2, m_tPrimeRows, shade.uniform("uTPrime"));
  setSurfaceUniforms(shade, req, map, width, height);
  if (certified()) gl::gl.Uniform4f(shade.uniform("uBackground"), background.r, background.g, background.b, background.a);
  gl::gl.DrawArrays(GL_TRIANGLES, 0, 3);
  gl::gl.Disable(GL_DEPTH_TEST);
  gl::gl.DepthMask(GL_TRUE);
  // GL_TIME_ELAPSED queries return garbage on Mesa 22.3 llvmpipe (~1e15 ns for a 200 ms
  // frame), so the GPU time is the wall time of the passes up to glFinish.
  gl::gl.Finish();
  stats.gpuSeconds += secondsSince(t0);
  stats.gpuFirstUse = stats.gpuFirstUse || m_builtProgram;
  throwIfError("drawing the frustum-form passes");
}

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
    // RGBA8: flipped and scaled in one pass, with no float copy (1920x1080 on llvmpipe: 30 -> 9 ms).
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
  throwIfError("reading back the image");
}

// B_pj = max_k Σ_i M_pi |g_ijk| for every image column p, in double: W (d+1)^3 multiply-adds
// (Sarti at 512 wide: ~1 ms), four j per texel (root.frag's uBound).
void GpuRenderer::uploadBound(int width, int degree) {
  const int n = degree + 1, kb = (n + 3) / 4;
  if (m_boundBasis.count != width || m_boundBasis.degree != degree) m_boundBasis = makePixelBasis(width, degree);
  const std::vector<double>& g = m_form.coefficients();
  std::vector<double> absG(g.size()), acc(static_cast<std::size_t>(n) * n);
  for (std::size_t i = 0; i < g.size(); ++i) absG[i] = std::fabs(g[i]);
  m_boundValues.assign(static_cast<std::size_t>(width) * kb * 4, 0.0f);
  for (int p = 0; p < width; ++p) {
    std::fill(acc.begin(), acc.end(), 0.0);
    const double* mp = m_boundBasis.row(p);
    for (int i = 0; i < n; ++i) {
      const double* a = absG.data() + static_cast<std::size_t>(i) * n * n;
      for (std::size_t jk = 0; jk < acc.size(); ++jk) acc[jk] += mp[i] * a[jk];
    }
    for (int j = 0; j < n; ++j) {
      const double* row = acc.data() + static_cast<std::size_t>(j) * n;
      // Rounded up to float: the bound must not shrink.
      const double b = *std::max_element(row, row + n) * (1.0 + 0x1p-23);
      m_boundValues[static_cast<std::size_t>(p) * kb * 4 + static_cast<std::size_t>(j)] = static_cast<float>(b);
    }
  }
  const std::size_t bytes = m_boundValues.size() * sizeof(float);
  if (m_bound.texture.id() == 0 || m_boundBytes != bytes) {
    m_bound = gl::makeBufferTexture(GL_RGBA32F, bytes, m_boundValues.data());
    m_boundBytes = bytes;
    return;
  }
  gl::gl.BindBuffer(GL_TEXTURE_BUFFER, m_bound.buffer.id());
  gl::gl.BufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(bytes), m_boundValues.data(), GL_STREAM_DRAW);
  gl::gl.BindBuffer(GL_TEXTURE_BUFFER, 0);
}

// Whether root.frag marked any ray uncertain (marks.frag). Leaves the root pass's depth state.
bool GpuRenderer::anyMarked(int degree) {
  gl::Program& marks = program(m_markPrograms, "marks.frag", degree, false);
  marks.use();
  gl::gl.Uniform1f(marks.uniform("uNdcDepth"), -0.5f); // window depth 0.25
  gl::gl.DepthFunc(GL_EQUAL);
  gl::gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  if (m_marksQuery.id() == 0) m_marksQuery = gl::Query::create();
  gl::gl.BeginQuery(GL_ANY_SAMPLES_PASSED, m_marksQuery.id());
  gl::gl.DrawArrays(GL_TRIANGLES, 0, 3);
  gl::gl.EndQuery(GL_ANY_SAMPLES_PASSED);
  gl::gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl::gl.DepthFunc(GL_GREATER);
  GLuint any = 0;
  gl::gl.GetQueryObjectuiv(m_marksQuery.id(), GL_QUERY_RESULT, &any);
  return any != 0;
}

// The rays root.frag marked uncertain (roots.y = 1): read back, traced by the CPU's certified
// path (double, then double-double; render/cpu/cpu_renderer.h, traceRays) and written back,
// so that shade.frag (which runs where the depth is 0.25) shades the repaired roots.
// roots.y becomes the root's low part (double programs) or 0; the rays even double-double
// could not decide are counted in stats.undecided and drawn with its best guess.
void GpuRenderer::repair(const RenderRequest& req, const FrustumMap& map, int width, int height, RenderStats& stats) {
  const auto t0 = Clock::now();
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  m_rootValues.resize(pixels * 4);
  gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m_target.rootFbo.id());
  gl::gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl::gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  gl::gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, m_rootValues.data());
  std::vector<RayAnswer> rays;
  for (std::size_t i = 0; i < pixels; ++i)
    if (m_rootValues[4 * i + 1] == 1.0f) {
      RayAnswer a;
      a.p = static_cast<int>(i % static_cast<std::size_t>(width));
      a.q = height - 1 - static_cast<int>(i / static_cast<std::size_t>(width)); // rows bottom-up in GL
      rays.push_back(a);
    }
  stats.repaired += static_cast<long long>(rays.size());
  if (!rays.empty()) {
    RenderStats cpu;
    traceRays(m_form, map, width, height, rays, cpu);
    const bool inDouble = usesDouble(req.degree);
    stats.undecided += cpu.undecided;
    for (const RayAnswer& a : rays) {
      float* texel = &m_rootValues[(static_cast<std::size_t>(height - 1 - a.q) * width + static_cast<std::size_t>(a.p)) * 4];
      texel[0] = a.found ? static_cast<float>(a.w) : -1.0f;
      texel[1] = a.found && inDouble ? static_cast<float>(a.w - static_cast<double>(texel[0])) : 0.0f; // shade.frag's low part
      texel[2] = static_cast<float>(a.gw);
      texel[3] = static_cast<float>(a.gv);
    }
    gl::gl.BindTexture(GL_TEXTURE_2D, m_target.roots.id());
    gl::gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    gl::gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGBA, GL_FLOAT, m_rootValues.data());
    gl::gl.BindTexture(GL_TEXTURE_2D, 0);
  }
  stats.repairSeconds += secondsSince(t0);
}

// G to the column pass: the uniform block (zero-padded to the size its program declares) or
// the buffer texture.
void GpuRenderer::uploadCoefficients(int degree) {
  const int n = degree + 1;
  Words g = packCoefficients(m_form.coefficients(), n, pack(degree));
  if (coefficientsInUniformBlock(degree)) {
    g.resize(static_cast<std::size_t>(blockTexels(degree)) * 4, 0u);
    gl::gl.BindBuffer(GL_UNIFORM_BUFFER, m_gBlock.id());
    gl::gl.BufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(g.size() * sizeof(std::uint32_t)), g.data(), GL_DYNAMIC_DRAW);
    gl::gl.BindBuffer(GL_UNIFORM_BUFFER, 0);
    return;
  }
  gl::gl.BindBuffer(GL_TEXTURE_BUFFER, m_g.buffer.id());
  gl::gl.BufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(g.size() * sizeof(std::uint32_t)), g.data(), GL_STREAM_DRAW);
  gl::gl.BindBuffer(GL_TEXTURE_BUFFER, 0);
}

RenderResult GpuRenderer::render(const RenderRequest& req) {
  checkRenderRequest(req);
  if (req.degree > maxDegree())
    throw GpuLimitError("degree " + std::to_string(req.degree) + " exceeds what this GL driver renders correctly (up to " +
                        std::to_string(maxDegree()) + " here)");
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
  RenderResult result;
  m_builtProgram = false;
  // Certified: G from double-double, with the stage's error measured (FrustumForm::stageError).
  const FrustumMap map = runCpuStage(req, m_form, result.stats, certified());

  const auto t0 = Clock::now();
  uploadBases(width, height, req.degree);
  uploadCoefficients(req.degree);
  const bool surfaceHere = req.surfaceBuffers && s == 1;
  ensureTarget(width, height, surfaceHere);
  throwIfError("uploading G");
  result.stats.uploadSeconds = secondsSince(t0);

  const auto t1 = Clock::now();
  drawPasses(req, map, width, height, result.stats);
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
