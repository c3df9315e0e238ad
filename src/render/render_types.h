// What a renderer is asked to draw and what it gives back; shared by the CPU and GPU renderers.
#pragma once

#include "core/camera.h"
#include "core/expr/tape.h"
#include "core/frustum_form.h"
#include "core/image.h"
#include "core/shading.h"

#include <vector>

namespace sc {

// One surface of a compositing render (RenderRequest::surfaces).
struct RenderSurface {
  const expr::Tape* formula = nullptr;
  int index = 0; // in scene order (hidden surfaces are left out of the request): the roots AOV's Sk
  Material front, back;
  double opacity = 1.0; // 0..1
};

// Crossings kept per ray: --layers, 1..16.
inline constexpr int kMaxLayers = 16;
inline constexpr int kDefaultLayers = 8;
// Compositing stops once the accumulated opacity is above this: what lies behind changes the
// 8-bit colour by at most 0.005 * 255 = 1.3 levels.
inline constexpr double kOpaqueEnough = 0.995;
// Crossings of different surfaces closer than this in w are blended in scene order: the GPU's
// certified position width δ (1e-4 of the clip depth range, ~2.6e-4 R), below which their order
// is rounding.
inline constexpr double kCrossingTie = 1e-4;
// Intersection lines: the ink's opacity, and its width in pixels (crossings of two surfaces
// closer than this many pixel footprints along the ray).
inline constexpr double kLineInk = 0.85;
inline constexpr double kLinePixels = 1.0;

struct RenderRequest {
  const expr::Tape* formula = nullptr;
  int degree = 1;
  Camera camera;
  ClipVolume clip;
  ShadingModel shading = ShadingModel::standard();
  int width = 512;
  int height = 512;
  int supersampling = 1;       // N: N x N samples per pixel, box-filtered
  int threads = 0;             // 0: one per hardware thread
  bool surfaceBuffers = false; // also fill depth/position/normal (one sample at each pixel center)
  bool readBack = true;        // GPU: false leaves the image in the renderer's target (GpuRenderer::blit)
  // GPU: screen tiles of the hierarchical frustum form (core/tile_ranges.h) in pixels; 0 picks
  // by degree (defaultTileSize), -1 (the default) turns them off: every ray is searched on its
  // whole clip interval. Off because they did not pay on llvmpipe (`surfcast bench --tiles
  // both`): the gallery views fill their clip spheres (few empty tiles), and a tile's root range,
  // most of the clip interval, saves a fraction of one subdivision step.
  int tileSize = -1;
  // Compositing: every crossing of each of these surfaces along the ray, in order, up to
  // `layers`, shaded with its own surface's material and blended front to back (core/ray_layers.h).
  // Used where not empty; formula and degree then are those of surfaces[0] and the highest degree
  // of them all (each surface's G is computed at that degree, so that the surfaces share M, N and
  // their texture layouts). Empty: the first root of formula, opaque (the fast path).
  std::vector<RenderSurface> surfaces;
  int layers = kDefaultLayers;
  bool rootLayers = false; // also fill SurfaceBuffers' Zk, Sk for k < layers (--aov roots)
  // A thin dark line where two surfaces meet: a crossing with another surface's crossing within
  // a pixel's width along the ray gets ink in front of it (cpu_layers.cpp, composite.frag).
  bool intersectionLines = false;
  // A frame of a sequence (a turntable, an animation, the viewer, the benchmark): on the GPU,
  // auto with fast fp64 may certify it in float where float decided the scene's earlier frames
  // (CertifiedFramePlan::beginFrame). Else, as for every one-shot render, in double:
  // both are certified, but a root pinned within δ may shade a pixel one 8-bit step apart, and
  // the same request must give the same image whatever was rendered before it.
  bool frameOfSequence = false;
  bool compositing() const { return !surfaces.empty(); }
};

struct RenderStats {
  double sampleSeconds = 0.0;          // F at the nodes
  double coefficientSeconds = 0.0;     // G
  double tileSeconds = 0.0;            // GPU: the tile ranges (core/tile_ranges.h)
  int tileSize = 0;                    // GPU: the tiles' side in pixels, 0 where off
  double emptyTiles = 0.0;             // GPU: the fraction of tiles that hold no surface
  double uploadSeconds = 0.0;          // GPU: G (and M, N when they change) to textures
  double gpuSeconds = 0.0;             // GPU: the passes, wall time up to glFinish
  bool gpuFirstUse = false;            // GPU: this render built programs, so gpuSeconds includes
                                       // building them and the driver's first compile of its code
  double readbackSeconds = 0.0;        // GPU: pixels back to memory
  double repairSeconds = 0.0;          // GPU, certified: reading back the marks and redoing those rays
  // GPU, first-root path: the share of gpuSeconds each pass took. The CPU's certified start
  // (clip intervals, banded columns or bounds, and their upload) is always timed; the GL passes
  // only with GpuRenderer::setPassTiming, which finishes each pass before the next begins.
  double columnPassSeconds = 0.0;
  double boundSeconds = 0.0;
  double rootPassSeconds = 0.0;
  double contractionPassSeconds = 0.0; // root.frag up to its contraction alone (not in gpuSeconds)
  double shadePassSeconds = 0.0;
  double raySeconds = 0.0;             // contraction, root finding and shading for all pixels
  double estimatedRelativeError = 0.0; // of the frustum form (FrustumForm::estimatedRelativeError)
  long long hits = 0;
  long long rootSteps = 0;
  // Certified paths (core/certified_root.h): rays traced, rays whose first pass was uncertain
  // and were redone in higher precision, and rays even the redo could not decide (drawn with
  // its best guess). Zero where the path does not certify (GPU --precision float/double).
  long long rays = 0;
  long long repaired = 0;
  long long undecided = 0;
  // Hits whose normal the frustum form could not certify (core/normal_bound.h), taken from the
  // formula's gradient on the CPU: near singular points zoomed in.
  long long formulaNormals = 0;
  // Certified float, where auto weighs float against double (GpuRenderer::countHalves): the rays
  // its whole band window left uncertain and its halves decided.
  long long halves = 0;
  long long touching = 0;    // compositing: crossings flagged as touching (even multiplicity, CertifiedRoot::touching)
  long long layersFound = 0; // compositing: crossings found (with layers ≤ RenderRequest::layers per ray)
  long long linePixels = 0;  // compositing, CPU: inked intersection-line crossings (RenderRequest::intersectionLines)
  bool certified = false;
  bool certifiedInDouble = false; // GPU, certified: this frame's programs ran in double (else float)
  double repairedFraction() const { return rays > 0 ? static_cast<double>(repaired) / static_cast<double>(rays) : 0.0; }
  double halvesFraction() const { return rays > 0 ? static_cast<double>(halves) / static_cast<double>(rays) : 0.0; }
  double undecidedFraction() const {
    return rays > 0 ? static_cast<double>(undecided) / static_cast<double>(rays) : 0.0;
  }
};

struct RenderResult {
  Image color;
  SurfaceBuffers surface;
  RenderStats stats;
};

// Largest image side and pixel count accepted (checked before anything is allocated).
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 64ll * 1024 * 1024;

// Throws std::invalid_argument for a missing formula or sizes out of range (before any
// allocation).
void checkRenderRequest(const RenderRequest& request);

// The CPU stage both renderers share: the frustum map of the request, G into form, and its
// timings and accuracy estimate into stats. `extended`: G also in double-double
// (FrustumForm::compute).
FrustumMap runCpuStage(const RenderRequest& request, FrustumForm& form, RenderStats& stats, bool extended = false);
// The same for every surface of a compositing request, each G at the request's degree, into forms
// (resized to match); the stage's timings add up.
FrustumMap runCpuStages(const RenderRequest& request, std::vector<FrustumForm>& forms, RenderStats& stats,
                        bool extended);

// Box filter of an s x s supersampled image.
Image downsampleBox(const Image& big, int s);

} // namespace sc
