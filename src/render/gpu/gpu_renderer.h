// The GPU renderer: the frustum form in GLSL (docs/method.md §4-7). A frame of one opaque
// surface is three fragment passes, column, root and shade, below; translucent or several
// surfaces take composite.frag's or nearest.frag's passes (gpu_composite.cpp), the repair
// marks.frag's, and the tests probe.frag (the table of passes, their files and defines:
// render/gpu/passes.h).
//
// CPU: G from the formula (core/frustum_form.h; double-double on the certified paths), uploaded
// every frame in a uniform block while it fits, else a buffer texture (coefficientsInUniformBlock);
// M, N and their derivatives as buffer textures, rebuilt only when the size or degree changes.
// Texels hold four floats (RGBA32F) or two doubles as 32-bit words (RGBA32UI): PACK, KP in
// shaders/lib/precision.glsl.
// Pass 1 (shaders/column.frag): T_pjk = Σ_i M_pi g_ijk (and T' with M') per image column,
// (d+1)^3 per column; k packed by PACK.
// Pass 2 (shaders/root.frag), over the clip volume's outline (core/clip_outline.h): c_k = Σ_j N_qj T_pjk per
// pixel, (d+1)^2, the first root, two of the gradient's components there.
// Pass 3 (shaders/shade.frag), where there is a root: the third component (T'), the exact
// normal, shading; color to an RGBA8 target, or with surface buffers color, world
// position/depth and normal to three float targets.
// Pass 2's depth, a mask of the pixels with a root, lets pass 3 skip the others (see
// shaders/README.md for why the outline and the mask pay on llvmpipe).
// One program per degree (cached): the degree is a compile-time constant (fast frames, and a
// compile of about a second on llvmpipe). Formula and parameter changes only re-upload G.
// Needs a current GL 3.3 core context with the entry points loaded (platform/context.h).
#pragma once

#include "core/column_bands.h"
#include "core/frustum_form.h"
#include "gl/objects.h"
#include "gl/program.h"
#include "render/cpu/cpu_renderer.h"
#include "render/certified_frame_plan.h"
#include "render/gpu/passes.h"
#include "render/render_types.h"

#include <initializer_list>
#include <map>

namespace sc {

// A degree this driver cannot render (see GpuRenderer::maxDegree).
class GpuLimitError : public gl::GlError {
public:
  using gl::GlError::GlError;
};

// "auto", "float" or "double".
GpuPrecision parsePrecision(const std::string& name);

class GpuRenderer {
public:
  explicit GpuRenderer(GpuPrecision precision = GpuPrecision::Auto);
  // Throws gl::GlError (incl. gl::ShaderError) on GL failures, CameraError for a degenerate
  // camera, std::invalid_argument for sizes out of range.
  RenderResult render(const RenderRequest& request);
  // The texture holding the last image rendered with readBack = false (RGBA8, rows bottom-up,
  // linear filtering, so a reduced-resolution or supersampled image scales smoothly); 0 before
  // the first render. The viewer draws it as an image in its window.
  GLuint colorTexture() const { return m_target.color.id(); }

  // This frame's choices (render/certified_frame_plan.h): whether degree d renders in double,
  // whether its certified programs carry a bound per coefficient (LOCAL_BOUNDS), whether
  // root.frag searches the band windows' halves without the whole (HALVES_FIRST). (The plan's
  // choices are per frame, one degree a frame; d only says which.)
  bool usesDouble(int /*d*/) const { return m_plan.usesDouble(); }
  bool localBounds(int d) const { return m_plan.localBounds(d); }
  bool halvesFirst(int d) const { return m_plan.halvesFirst(d); }
  // Time each GL pass (RenderStats::columnPassSeconds, ..): glFinish after each, which keeps a
  // pass from overlapping the next (on llvmpipe they do not overlap anyway: surfcast bench
  // --passes).
  void setPassTiming(bool on) { m_passTiming = on; }
  // Count the rays certified float decided on the halves of their band window
  // (RenderStats::halves) in every frame, not only where auto weighs them: one more depth query
  // a frame (surfcast render -v, surfcast bench).
  void setCountHalves(bool on) { m_plan.setCountHalves(on); }
  // Whether frames are certified (GpuPrecision::Auto).
  bool certified() const { return m_plan.certified(); }
  // The highest degree the renderer draws: the formula language's limit, 40 (Mesa 22.3's
  // llvmpipe drew wrong images from 33 on until lib/bernstein.glsl split its loops at 32
  // iterations: tests/loop_unroll_test.cpp). render() throws GpuLimitError above.
  int maxDegree() const;
  // Whether degree d's G goes to the column pass in a uniform block (while the block, sized
  // for d's program, fits GL_MAX_UNIFORM_BLOCK_SIZE), else in a buffer texture.
  bool coefficientsInUniformBlock(int d) const;

private:
  struct Target {
    int width = 0, height = 0;
    bool surfaceBuffers = false;
    gl::Framebuffer fbo; // color [, position, normal] + depth: shade.frag
    gl::Texture color, position, normal;
    gl::Framebuffer rootFbo; // roots + depth: root.frag
    gl::Texture roots;       // RGBA32F: root.frag's (w, low part of w or the mark 1, ∂g/∂w, ∂g/∂v)
    gl::Texture depth;       // root.frag's mask for shade.frag: 0 where there is a root
  };

  gl::Program& program(std::map<int, gl::Program>& cache, gpu::Pass pass, int degree, bool surfaceBuffers);
  void drawClipOutline(gl::Program& p, const FrustumMap& map);
  // pass: Root, or Contraction (root.frag up to its contraction: setPassTiming's split).
  void drawRootPass(const RenderRequest& req, const FrustumMap& map, int width, int height, gpu::Pass pass);
  void uploadBases(int width, int height, int degree);
  int pack(int degree) const { return usesDouble(degree) ? 2 : 4; }
  // KP: texels per row of (d+1) coefficients, ceil((d+1) / PACK).
  int texelsPerRow(int degree) const { return (degree + pack(degree)) / pack(degree); }
  // G, M, N, T, T': four floats (RGBA32F) or two doubles as 32-bit words (RGBA32UI) per texel.
  GLenum texelFormat(int degree) const { return usesDouble(degree) ? GL_RGBA32UI : GL_RGBA32F; }
  int coefficientArraySize(int degree) const;
  int blockTexels(int degree) const; // vec4s in the G block of degree's program
  void uploadCoefficients(const FrustumForm& form, int degree);
  void ensureTarget(int width, int height, bool surfaceBuffers);
  glm::vec4 bindClearedShadeTarget(const RenderRequest& req); // returns the background
  void drawPasses(const RenderRequest& req, const FrustumMap& map, int width, int height, RenderStats& stats);
  void setSurfaceUniforms(gl::Program& p, const RenderRequest& req, const FrustumMap& map, int width, int height);
  // δ: the width in the world a certain root is pinned to (root.frag's uPositionWorld).
  static double positionWorld(const FrustumMap& map, int height);
  void setCertifiedUniforms(gl::Program& root, const FrustumMap& map, int degree, int height);
  void setNormalBound(gl::Program& root, int degree);
  void readBack(int width, int height, Image* color, SurfaceBuffers* surface);
  void uploadCertifiedStart(const FrustumMap& map, int width, int height, int degree);
  void computeBound(const FrustumForm& form, int width, int degree, float* into);
  // Certified float: root.frag's T from the CPU in double, restricted to bands of rows in v and
  // to the bands' windows in w, rounded to float (core/column_bands.h), so that the bound holds
  // no cancellation over i and little over j (shaders/README.md, "Certified float").
  bool columnsOnCpu(int degree) const { return certified() && !usesDouble(degree); }
  void uploadColumnBands(const FrustumMap& map, int width, int height, int degree);
  void uploadClipIntervals(const FrustumMap& map, int width, int height);
  void uploadBoundValues();
  // The units of E_k (setCertifiedUniforms): the contraction's rounding, the CPU stage's error;
  // `banded`: for contractCertified's start from the banded columns, else boundContract's.
  void setBoundUnit(gl::Program& p, const char* name, const FrustumForm& form, int degree, bool banded) const;
  std::size_t boundFloats(int width, int degree) const; // the size of one form's B
  // Compositing (RenderRequest::surfaces; gpu_composite.cpp): composite.frag over every
  // surface's T, the pixels it marked redone by the CPU (cpu_layers.h).
  RenderResult renderComposite(const RenderRequest& req);
  void drawCompositePasses(const RenderRequest& req, const FrustumMap& map, int width, int height, RenderStats& stats,
                           Image* color, SurfaceBuffers* surface);
  void uploadCompositeColumns(const RenderRequest& req, int width);
  // Certified float over several surfaces (composite.frag's and nearest.frag's BANDED_LAYERS):
  // every surface's banded columns, and the uniforms of lib/band_halves.glsl.
  void uploadCompositeBands(const RenderRequest& req, int width, int height);
  void setBandedLayerUniforms(gl::Program& p, int basisUnit, int windowUnit);
  void drawComposite(const RenderRequest& req, const FrustumMap& map, int width, int height, int layerGroup);
  void ensureCompositeTarget(); // after ensureTarget: follows m_target
  void readRootLayers(const RenderRequest& req, const FrustumMap& map, int width, int height, SurfaceBuffers& surface,
                      std::vector<char>& marked);
  void markFrom(GLenum attachment, int width, int height, std::vector<char>& marked);
  void repairComposite(const RenderRequest& req, const FrustumMap& map, int width, int height,
                       const std::vector<char>& marked, Image* color, SurfaceBuffers* surface, RenderStats& stats);
  void uploadColor(const Image& color);
  void setCompositeUniforms(gl::Program& p, const RenderRequest& req);
  // composite.frag's, nearest.frag's and shade.frag's (NEAREST) programs for several surfaces.
  gl::Program& layeredProgram(gpu::Pass pass, int degree, int surfaces, bool surfaceBuffers, bool rootLayers);
  // Several opaque surfaces without intersection lines (gpu_nearest.cpp): nearest.frag once per
  // surface, then shade.frag (NEAREST) where there is a root. Returns whether any ray was
  // marked uncertain, and adds those to `marked`.
  static bool nearestOnly(const RenderRequest& req);
  void ensureNearestTarget(); // likewise
  bool drawNearestPasses(const RenderRequest& req, const FrustumMap& map, int width, int height,
                         std::vector<char>& marked);
  void drawNearestShade(const RenderRequest& req, const FrustumMap& map, int width, int height, int last);
  void uploadTileRanges(const RenderRequest& req, int width, int height, RenderStats& stats);
  void uploadTileValues();
  void drawMarksAtDepths(int degree, std::initializer_list<float> ndcDepths);
  GLuint samplesAtDepths(int degree, GLenum target, std::initializer_list<float> ndcDepths, gl::Query& query);
  bool anyMarked(int degree);
  long long countHalves(int degree);
  void repair(const RenderRequest& req, const FrustumMap& map, int width, int height, RenderStats& stats);
  void writeRepairedRoots(const std::vector<RayAnswer>& rays, int height);

  FrustumForm m_form;
  std::vector<FrustumForm> m_layerForms; // compositing: one G per surface
  std::map<int, gl::Program> m_compositePrograms;
  gl::BufferTexture m_tLayers, m_tPrimeLayers; // compositing: T, T' of every surface, one after another
  std::size_t m_layerBytes = 0;
  // Certified float over several surfaces: the last surface's banded columns (every surface's
  // have its layout: setBandedLayerUniforms), the others' only in the textures below.
  ColumnBands m_layerBands;
  // Their T, windows, scales (where T has no padding for them) and T', surface after surface.
  gl::BufferTexture m_layerBandT, m_layerBandWindow, m_layerBandScale, m_layerBandTPrime;
  gl::Framebuffer m_compositeFbo;  // color [, position, normal], mark: composite.frag
  gl::Framebuffer m_rootLayersFbo; // four crossing targets and the mark (ROOT_LAYERS)
  gl::Texture m_mark, m_rootLayerTargets[4];
  struct NearestTarget {
    gl::Framebuffer fbo;    // roots, who + m_target's depth: nearest.frag
    gl::Texture roots, who; // RGBA32F: root.frag's roots; RG32F: (surface, mark)
  };
  NearestTarget m_nearest[2]; // ping-pong: pass s writes m_nearest[s % 2], reads the other
  int m_targetGeneration = 0; // counts m_target's rebuilds: the targets that attach its textures follow it
  int m_compositeGeneration = -1, m_nearestGeneration = -1;
  std::map<int, gl::Program> m_columnPrograms, m_rootPrograms, m_markPrograms, m_shadePrograms;
  std::map<int, gl::Program> m_contractionPrograms; // gpu::Pass::Contraction, with pass timing only
  gl::Query m_marksQuery; // certified: whether any ray was marked (marks.frag)
  gl::Query m_halvesQuery; // certified float: how many rays the band windows' halves decided
  gl::VertexArray m_vao;
  gl::BufferTexture m_g, m_m;                   // column pass: G (beyond the uniform block), M
  gl::Texture m_t, m_tPrime;                    // column pass: targets
  gl::BufferTexture m_n, m_tRows, m_tPrimeRows; // root, shade: N, and T, T' copied from the targets
  gl::Buffer m_gBlock;
  gl::BufferTexture m_bound; // certified: B_pjk = Σ_i M_pi |g_ijk| (root.frag's uBound)
  PixelBasis m_boundBasis;   // M in double for B
  std::vector<float> m_boundValues, m_rootValues;
  ColumnBands m_columnBands;                   // certified float: T by column and band (columnsOnCpu)
  gl::BufferTexture m_bandBasis, m_bandWindow; // its rows' local N and its windows in w (root.frag)
  gl::BufferTexture m_bandTPrime, m_bandTV;    // its deep bands' T' and T^v (root.frag's normals there)
  bool m_frameDeepBands = false;               // this frame has deep bands: root.frag's DEEP_BANDS
  std::vector<float> m_clipValues;             // certified: every pixel's clip interval from the CPU
  gl::BufferTexture m_clip;                    // (computeClipIntervals), the certified passes' uClip
  gl::BufferTexture m_tileRanges; // per tile (w0, w1): root.frag's uTileRange (uploadTileRanges)
  std::vector<float> m_tileValues;
  int m_tileSize = 1, m_tileColumns = 1;
  gl::Framebuffer m_columnFbo;
  int m_basisWidth = 0, m_basisHeight = 0, m_basisDegree = -1;
  bool m_basisDouble = false;
  bool m_doubleAvailable = false;
  CertifiedFramePlan m_plan; // the per-frame choices; GpuRenderer draws what they say
  // The plan's view of a request, and whether its view is deep (CertifiedFramePlan::prefersFloat).
  FrameRequest frameOf(const RenderRequest& req) const;
  bool deepView(const FrustumMap& map, int height) const;
  // After the CPU stage, both paths (one surface, several): this frame in certified float where
  // the plan prefers it (a deep view, a high degree), whatever fp64 offers.
  void preferFloatWhereDue(int degree, const FrustumMap& map, int height);
  Target m_target;
  int m_maxTextureSize = 0;
  int m_maxBufferTexels = 0;   // GL_MAX_TEXTURE_BUFFER_SIZE
  bool m_builtProgram = false; // since the last render() began
  bool m_passTiming = false;
  int m_maxUniformBlockSize = 0;
};

} // namespace sc
