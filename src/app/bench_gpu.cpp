// surfcast bench --stage gpu: frames of a camera turning once around each surface, on a
// headless context (SURFCAST_WITH_GL=ON).
//
// Columns, in ms per frame over the steady frames (the first frame, which compiles the program
// and builds M and N, is reported apart as "first", with any later frame that built programs,
// which is then rendered again): F+G (CPU stage), upload, GPU (the passes
// to a finished image, the certified repair included), frame = F+G + upload + GPU, readback
// (pixels to memory), wall (the clock around the whole render call: everything above plus
// what falls between), FPS = 1000 / wall. "repaired" and "undecided": the certified path's
// shares of the image's rays (GpuRenderer::repair), over all frames; "repair": the ms of "GPU"
// spent reading the marks back and redoing those rays; "-" where the precision does not
// certify; "double": the share of frames certified in double (auto with fast fp64: a scene's
// first frame, and the frames where float redid too many rays); "halves": the share of rays
// certified float decided only on the halves of their band window (a second or third
// contraction and search on the GPU; GpuRenderer::countHalves). "tile": the side in pixels of
// the hierarchical frustum form's screen tiles ("off": none), "empty": the share of tiles with
// no surface, "tiles": the ms of "F+G" spent on them.
// With --sweep (3 degrees or more), the exponent p of ms = a (d+1)^p fitted to the frame and to
// the GPU passes. With --precision a,b (an A/B in one run) or --rounds N, each scene runs on
// each precision in turn, N times, a row each, then a "#" line with min and median wall ms.
// With --passes, after each row a "#" line splits "GPU" by pass (GpuRenderer::setPassTiming):
// the column pass, the CPU's certified start ("start": clip intervals, banded columns or
// bounds, uploaded), the root pass, the repair (marks read back, rays redone on the CPU) and
// the shading pass; "other" is what is left of "GPU" (the marks query, state changes). The
// root pass is split in two by drawing it once more, first, only up to its (first)
// contraction (gpu::Pass::Contraction; not in "GPU"): "contraction" is that pass (the pixel's
// clip interval, tile range, band window and the contraction with its bound), "finder" the
// rest of the root pass (the root finder, the halves' second and third contraction, the
// output).
#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/gpu_session.h"
#include "app/headless_context.h"
#include "app/scene_options.h"
#include "core/timing.h"
#include "platform/context.h"
#include "render/gpu/gpu_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

namespace sc::app {
namespace {

struct Totals {
  double first = 0, fg = 0, upload = 0, gpu = 0, readback = 0, repair = 0, wall = 0, tiles = 0, empty = 0;
  double column = 0, start = 0, root = 0, contraction = 0, shade = 0; // --passes
  int tileSize = 0;
  int doubleFrames = 0; // certified in double (CertifiedFramePlan::beginFrame)
  RenderStats certified;

  void add(const RenderStats& s, double seconds) {
    fg += s.sampleSeconds + s.coefficientSeconds + s.tileSeconds;
    tiles += s.tileSeconds;
    empty += s.emptyTiles;
    tileSize = s.tileSize;
    upload += s.uploadSeconds;
    gpu += s.gpuSeconds;
    readback += s.readbackSeconds;
    repair += s.repairSeconds;
    column += s.columnPassSeconds;
    start += s.boundSeconds;
    root += s.rootPassSeconds;
    contraction += s.contractionPassSeconds;
    shade += s.shadePassSeconds;
    wall += seconds;
    certified.rays += s.rays;
    certified.repaired += s.repaired;
    certified.undecided += s.undecided;
    certified.halves += s.halves;
    doubleFrames += s.certifiedInDouble ? 1 : 0;
  }
};

void printHeader() {
  std::printf("%-20s %4s %10s %5s %6s %8s %8s %8s %8s %8s %8s %9s %8s %8s %9s %9s %8s %7s %9s\n", "surface", "deg",
              "size", "tile", "empty", "first", "F+G", "tiles", "upload", "GPU", "frame", "readback", "wall", "FPS",
              "repaired", "undecided", "repair", "double", "halves");
}

void printRow(const std::string& name, int degree, int w, int h, const Totals& t, int frames, bool certified) {
  const double n = frames;
  const double frame = (t.fg + t.upload + t.gpu) / n;
  const std::string tile = t.tileSize > 0 ? std::to_string(t.tileSize) : "off";
  std::printf("%-20s %4d %10s %5s %5.1f%% %8.1f %8.3f %8.3f %8.3f %8.1f %8.1f %9.1f %8.1f %8.1f", name.c_str(), degree,
              (std::to_string(w) + "x" + std::to_string(h)).c_str(), tile.c_str(), 100.0 * t.empty / n, 1e3 * t.first,
              1e3 * t.fg / n, 1e3 * t.tiles / n, 1e3 * t.upload / n, 1e3 * t.gpu / n, 1e3 * frame, 1e3 * t.readback / n,
              1e3 * t.wall / n, n / t.wall);
  if (certified)
    std::printf(" %8.3f%% %8.4f%% %8.1f %6.0f%% %8.3f%%\n", 100.0 * t.certified.repairedFraction(),
                100.0 * t.certified.undecidedFraction(), 1e3 * t.repair / n, 100.0 * t.doubleFrames / n,
                100.0 * t.certified.halvesFraction());
  else std::printf(" %9s %9s %8s %7s %9s\n", "-", "-", "-", "-", "-");
  std::fflush(stdout);
}

// --passes: "GPU" of the row above, by pass.
void printPasses(const std::string& name, const Totals& t, int frames) {
  const double k = 1e3 / frames;
  const double other = t.gpu - t.column - t.start - t.root - t.repair - t.shade;
  std::printf("#   passes of %s, ms per frame: column %.2f, start %.2f, root %.2f (contraction %.2f, finder %.2f), "
              "repair %.2f, shade %.2f, other %.2f\n",
              name.c_str(), k * t.column, k * t.start, k * t.root, k * t.contraction, k * (t.root - t.contraction),
              k * t.repair, k * t.shade, k * other);
  std::fflush(stdout);
}

struct Timing {
  double frame = 0.0, gpu = 0.0, wall = 0.0; // ms per steady frame, of the first size and tile setting
};

Timing benchScene(GpuRenderer& renderer, const Scene& scene, const GpuBenchOptions& o, int layers = kDefaultLayers,
                  const std::string& label = "") {
  const CompiledScene c = compileScene(scene);
  Timing first;
  for (const std::string& size : o.sizes)
    for (int tileSize : o.tileSizes) {
      SceneOptions so;
      so.size = size;
      int w = 0, h = 0;
      so.imageSize(w, h);
      RenderRequest req = sceneRequest(scene, c, w, h);
      req.tileSize = tileSize;
      req.layers = layers;
      req.frameOfSequence = true; // a turntable
      const Camera base = scene.effectiveCamera();
      Totals t;
      for (int f = 0; f <= o.frames; ++f) {
        req.camera = turnedAboutUp(base, static_cast<double>(f) / o.frames);
        auto t0 = Clock::now();
        RenderResult r = renderer.render(req);
        double seconds = secondsSince(t0);
        if (f > 0 && r.stats.gpuFirstUse) { // a later frame that built programs (auto's switch to
          t.first += seconds;               // float, CertifiedFramePlan::beginFrame): again
          t0 = Clock::now();
          r = renderer.render(req);
          seconds = secondsSince(t0);
        }
        if (f == 0) t.first += seconds;
        else t.add(r.stats, seconds);
      }
      printRow(label.empty() ? scene.name : label, c.degree, w, h, t, o.frames, renderer.certified());
      if (o.passes) printPasses(label.empty() ? scene.name : label, t, o.frames);
      if (first.frame == 0.0)
        first = {1e3 * (t.fg + t.upload + t.gpu) / o.frames, 1e3 * t.gpu / o.frames, 1e3 * t.wall / o.frames};
    }
  return first;
}

// The exponent p of ms ≈ a (d + 1)^p, least squares on the logarithms ("Speed", lever 4: the
// contraction per pixel grows as (d+1)^2, the root finder's steps as d^2 each; the CPU stage as
// (d+1)^4 once per frame).
void printFit(const char* what, const std::vector<std::pair<int, double>>& points) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(points.size());
  for (const auto& [d, ms] : points) {
    const double x = std::log(d + 1.0), y = std::log(ms);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double p = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = std::exp((sy - p * sx) / n);
  std::printf("# sweep fit, %s: ms = %.3g (d+1)^%.2f over degrees %d-%d (%zu points)\n", what, a, p,
              points.front().first, points.back().first, points.size());
}

// Transparency and several surfaces ("--compositing"): Barth's sextic opaque (the first-root
// path), at opacity 0.5 with K = 1, 2, 4, 8 layers (compositing), and with the unit sphere
// (two opaque surfaces); the ratios the issue sets targets for, and the cost per extra layer.
void benchCompositing(GpuRenderer& renderer, const GpuBenchOptions& o) {
  const Scene barth = loadGallerySurface("barth-sextic");
  const double opaque = benchScene(renderer, barth, o, 1, "barth opaque").wall;
  Scene translucent = barth;
  translucent.opacity = 0.5;
  std::vector<std::pair<int, double>> layered;
  for (int k : {1, 2, 4, 8})
    layered.emplace_back(k, benchScene(renderer, translucent, o, k, "barth a=0.5 K=" + std::to_string(k)).wall);
  Scene pair = barth;
  pair.moreSurfaces.push_back(SceneSurface{"x^2+y^2+z^2-1", {}, barth.shading.back, barth.shading.front, 1.0, true});
  const double two = benchScene(renderer, pair, o, kDefaultLayers, "barth + sphere").wall;
  std::printf("# compositing, wall ms per frame (readback and repair included): barth a=0.5 K=8 / opaque = %.2f "
              "(target <= 3); barth + sphere / barth = %.2f (target <= 2.2); per extra layer %.1f ms (K=1 -> 8: %.1f "
              "-> %.1f ms)\n",
              layered.back().second / opaque, two / opaque, (layered.back().second - layered.front().second) / 7.0,
              layered.front().second, layered.back().second);
}

// One scene on every renderer (--precision a,b,..), --rounds times in turn, so that the machine's
// drift falls on all alike; with more than one row per scene, each row's label names its
// precision and a summary line gives min and median wall ms and their ratios to the first
// precision's. Returns the first precision's first timing.
Timing benchInTurn(std::vector<std::unique_ptr<GpuRenderer>>& renderers, const Scene& scene,
                   const GpuBenchOptions& o) {
  const bool labelled = renderers.size() > 1 || o.rounds > 1;
  std::vector<std::vector<double>> walls(renderers.size());
  Timing first;
  for (int round = 0; round < o.rounds; ++round)
    for (std::size_t i = 0; i < renderers.size(); ++i) {
      const std::string label = labelled ? scene.name + "@" + o.precisions[i] : "";
      const Timing t = benchScene(*renderers[i], scene, o, kDefaultLayers, label);
      walls[i].push_back(t.wall);
      if (round == 0 && i == 0) first = t;
    }
  if (!labelled) return first;
  const auto minMedian = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return std::pair{v.front(), v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m])};
  };
  const auto [min0, median0] = minMedian(walls.front());
  std::printf("# %s, wall ms min / median of %d rounds:", scene.name.c_str(), o.rounds);
  for (std::size_t i = 0; i < renderers.size(); ++i) {
    const auto [lo, mid] = minMedian(walls[i]);
    std::printf(" %s %.1f / %.1f", o.precisions[i].c_str(), lo, mid);
    if (i > 0) std::printf(" (x%.2f / x%.2f)", lo / min0, mid / median0);
    std::printf(i + 1 < renderers.size() ? ";" : "\n");
  }
  std::fflush(stdout);
  return first;
}

// --zoom: surfaces of degree 3 to 12, each zoomed onto one of its nodes (found by Newton's
// method on ∇f from the gallery's formulas, within ~1e-12 of the node: far below a pixel at
// 10^7), the camera at the default view's offset from the node, the field of view (or the
// orthographic height) divided by the factor; each turns about the node as the default views
// do. The issue's targets (issue 35): at most 1% of the rays to the CPU, a frame at most twice
// the default view's.
struct ZoomScene {
  const char* surface;
  glm::dvec3 node;
};
const ZoomScene kZoomScenes[] = {
    {"cayley-cubic", {1.0, 1.0, -1.0}},
    {"togliatti-quintic", {-0.53799880957116597, 0.39087901516970908, -0.53799880957116597}},
    {"barth-sextic", {0.5, -0.80901699437494745, -0.3090169943749474}},
    {"endrass-octic", {-1.0, 1.0, -1.5}},
    {"sarti-dodecic", {1.3090169943749475, -2.1180339887498949, -0.80901699437494745}},
};

Scene zoomedOnto(const Scene& scene, const glm::dvec3& node, double zoom) {
  Scene zoomed = scene;
  Camera c = scene.effectiveCamera();
  c.eye = node + (c.eye - c.target);
  c.target = node;
  c.fovYDegrees /= zoom;
  c.orthoHeight /= zoom;
  zoomed.camera = c;
  char label[64];
  std::snprintf(label, sizeof label, "%s@%.0e", scene.name.c_str(), zoom);
  zoomed.name = label;
  return zoomed;
}

void benchZoom(std::vector<std::unique_ptr<GpuRenderer>>& renderers, const GpuBenchOptions& o) {
  for (const ZoomScene& z : kZoomScenes) {
    const Scene scene = loadGallerySurface(z.surface);
    const double wall = benchInTurn(renderers, scene, o).wall;
    std::vector<double> ratios;
    for (double zoom : o.zooms) ratios.push_back(benchInTurn(renderers, zoomedOnto(scene, z.node, zoom), o).wall / wall);
    std::printf("# %s zoomed onto its node at (%.6g, %.6g, %.6g), wall ms over the default view's:", z.surface,
                z.node.x, z.node.y, z.node.z);
    for (std::size_t i = 0; i < ratios.size(); ++i) std::printf(" %.0e %.2fx", o.zooms[i], ratios[i]);
    std::printf("\n");
  }
}

// The gallery surfaces, then the compact formula at each sweep degree.
void benchAll(const GpuBenchOptions& o) {
  std::vector<std::unique_ptr<GpuRenderer>> renderers;
  for (const std::string& precision : o.precisions)
    renderers.push_back(std::make_unique<GpuRenderer>(parsePrecision(precision)));
  for (auto& r : renderers) {
    r->setPassTiming(o.passes);
    r->setCountHalves(true); // the "halves" column
  }
  GpuRenderer& renderer = *renderers.front();
  if (o.compositing) {
    benchCompositing(renderer, o);
    return;
  }
  for (const std::string& name : o.surfaces) benchInTurn(renderers, loadGallerySurface(name), o);
  if (!o.zooms.empty()) benchZoom(renderers, o);
  std::vector<std::pair<int, double>> frames, gpu;
  for (int d : o.sweep) {
    const Scene s = compactTestScene(d);
    if (d > renderer.maxDegree()) {
      std::printf("%-20s %4d  above this GL driver's limit (%d): surfcast render uses the CPU renderer\n",
                  s.name.c_str(), d, renderer.maxDegree());
      continue;
    }
    const Timing t = benchInTurn(renderers, s, o);
    frames.emplace_back(d, t.frame);
    gpu.emplace_back(d, t.gpu);
  }
  if (frames.size() >= 3) {
    printFit("frame", frames);
    printFit("GPU passes", gpu);
  }
}

} // namespace

int runGpuBench(const GpuBenchOptions& o) {
  const auto context = openHeadlessContext(o.gl, o.glDebug);
  std::printf("# surfcast bench --stage gpu: %s via %s; %d frames of a turning camera; times in ms per frame\n",
              platform::rendererString().c_str(), context->backend().c_str(), o.frames);
  printHeader();
  try {
    benchAll(o);
  } catch (const gl::GlError& e) {
    throw UserError{kExitNoRenderer, std::string("GPU renderer: ") + e.what()};
  }
  return kExitOk;
}

} // namespace sc::app
