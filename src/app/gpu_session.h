// The GPU side of the surfcast command, behind a GL-free interface, so that the CLI builds
// without any GL package (SURFCAST_WITH_GL=OFF): app/gpu_session.cpp implements it on a
// headless context and the GPU renderer; app/without_gl.cpp, in a GL-free build, refuses in
// one line (exit 4) and points at --renderer cpu.
#pragma once

#include "render/render_types.h"

#include <memory>
#include <string>
#include <vector>

namespace sc::app {

struct RendererChoice {
  std::string renderer = "auto"; // auto | gpu | cpu (app/render_session.h says what auto picks)
  std::string gl = "auto";       // auto | egl | osmesa
  std::string precision = "auto";
  bool glDebug = false;        // --gl-debug: the driver's KHR_debug messages on stderr
  bool glOptionsGiven = false; // --gl, --precision or --gl-debug given: auto means the GPU
  bool countHalves = false;    // -v: RenderStats::halves in every frame (GpuRenderer::setCountHalves)
  int frames = 1;              // frames the command will render (auto weighs GL's start-up by them)
};

// Whether this build has the GPU renderer (SURFCAST_WITH_GL).
bool gpuBuiltIn();
// The renderer --renderer defaults to: "auto" where the GPU renderer is built in, else "cpu".
inline std::string defaultRenderer() { return gpuBuiltIn() ? "auto" : "cpu"; }
// Whether a hardware GPU is there (an EGL device that is not a software rasterizer); false in a
// build without GL.
bool hardwareGpuPresent();

// A headless GL context and the GPU renderer, made once for the life of a command.
class GpuSession {
public:
  virtual ~GpuSession() = default;
  // Throws UserError (exit 4) on GL failures; CameraError and std::invalid_argument as
  // GpuRenderer::render does.
  virtual RenderResult render(const RenderRequest& request) = 0;
  virtual int maxDegree() const = 0;
  // "gpu: EGL surfaceless, llvmpipe ... / 4.5 ...".
  virtual const std::string& description() const = 0;
};

// The GL renderer a headless context finds here, or why there is none (surfcast --version -v).
std::string describeRenderer();

// Throws UserError (exit 4) when no context can be made or the build has no GL.
std::unique_ptr<GpuSession> openGpuSession(const RendererChoice& choice);

// surfcast bench --stage gpu: frames of a turning camera per surface and size.
struct GpuBenchOptions {
  std::string gl = "auto";
  bool glDebug = false;
  std::vector<std::string> precisions{"auto"}; // each scene on each, in turn (an A/B in one run)
  int rounds = 1;                             // turns per scene
  std::vector<int> tileSizes{-1}; // RenderRequest::tileSize, a row each (0: by degree, -1: off)
  int frames = 10;
  std::vector<std::string> sizes;    // "WxH"
  std::vector<std::string> surfaces; // gallery names
  std::vector<int> sweep;            // degrees of the compact formula
  bool compositing = false;          // the transparency and several-surfaces rows instead
  bool passes = false;               // a line per row with each pass's ms (GpuRenderer::setPassTiming)
  std::vector<double> zooms;         // the zoomed views onto nodes (benchZoom), by these factors
};
int runGpuBench(const GpuBenchOptions& options);

} // namespace sc::app
