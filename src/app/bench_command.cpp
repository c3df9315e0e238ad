#include "app/bench_singular.h"
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/gpu_session.h"
#include "app/scene_options.h"
#include "core/frustum.h"
#include "core/frustum_form.h"
#include "core/timing.h"
#include "render/cpu/cpu_renderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

namespace sc::app {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

std::vector<int> parseList(const std::string& s) {
  std::vector<int> out;
  std::size_t pos = 0;
  while (pos < s.size()) {
    std::size_t end = s.find(',', pos);
    if (end == std::string::npos) end = s.size();
    const std::string part = s.substr(pos, end - pos);
    const std::size_t dash = part.find('-');
    try {
      if (dash == std::string::npos) {
        out.push_back(std::stoi(part));
      } else {
        for (int v = std::stoi(part.substr(0, dash)); v <= std::stoi(part.substr(dash + 1)); ++v) out.push_back(v);
      }
    } catch (const std::exception&) {
      throw UserError{kExitBadInput, "list '" + s + "': expected numbers and ranges such as 2-40 or 256,512"};
    }
    pos = end + 1;
  }
  return out;
}

class BenchCommand : public Command {
public:
  explicit BenchCommand(CLI::App& parent) {
    m_sub =
        parent.add_subcommand("bench", "Print timings: the GPU renderer (default) or the CPU stage and CPU renderer");
    m_sub
        ->add_option("--stage", m_stage,
                     "gpu: frames of a turning camera on the GPU renderer; cpu: F, G and the CPU renderer per degree")
        ->check(CLI::IsMember({"gpu", "cpu"}))
        ->capture_default_str();
    m_sub->add_option("--frames", m_frames, "GPU: frames of the turning camera per surface and size")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    m_sub->add_option("--gpu-sizes", m_gpuSizes, "GPU: image sizes, e.g. 512,1920x1080")->capture_default_str();
    m_sub
        ->add_option("--precision", m_precision,
                     "GPU: shader precision, auto (certified), float or double (plain); several, e.g. float,auto: "
                     "each scene on each in turn (an A/B in one run)")
        ->delimiter(',')
        ->check(CLI::IsMember({"auto", "float", "double"}))
        ->capture_default_str();
    m_sub->add_option("--rounds", m_rounds, "GPU: turns per scene over the precisions (min and median wall ms)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    m_sub
        ->add_option("--tiles", m_tiles,
                     "GPU: screen tiles of the hierarchical frustum form, on, off, or both (A/B: a row each)")
        ->check(CLI::IsMember({"on", "off", "both"}))
        ->capture_default_str();
    m_sub->add_option("--gl", m_gl, "GPU: GL context, auto, egl, osmesa or egl-es (OpenGL ES 3.0, as WebGL2)")
        ->check(CLI::IsMember({"auto", "egl", "osmesa", "egl-es"}))
        ->capture_default_str();
    m_sub->add_flag("--gl-debug", m_glDebug, "GPU: print the GL driver's debug messages (KHR_debug) on stderr");
    m_sub->add_option("--degrees", m_degrees, "Degrees of the compact test formula, e.g. 2-40")->capture_default_str();
    m_sub->add_option("--sweep", m_sweep, "GPU: also the compact formula at these degrees, e.g. 2-40 (empty: none)")
        ->capture_default_str();
    m_sub->add_option("--sizes", m_sizes, "Image sizes for the CPU renderer, e.g. 256,512 (empty: none)")
        ->capture_default_str();
    m_sub->add_option("--surfaces", m_surfaces, "Gallery surfaces to time as well")->delimiter(',');
    m_sub->add_option("--repeat", m_repeat, "Repetitions of the CPU stage (median)")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    m_sub->add_option("--threads", m_threads, "CPU renderer threads (0: all cores)")->check(CLI::Range(0, 256));
    m_sub->add_flag("--passes", m_passes,
                    "GPU: a line per row with each pass's ms: column, the CPU's certified start, root, repair, "
                    "shade (each GL pass finished before the next)");
    m_sub->add_flag("--compositing", m_compositing,
                    "GPU: Barth's sextic opaque, at opacity 0.5 with 1-8 layers, and with a sphere (the ratios)");
    m_sub
        ->add_option("--zoom", m_zooms,
                     "GPU: also surfaces of degree 3-12 zoomed onto one of their nodes by these factors, e.g. "
                     "1e3,1e5,1e7, each beside its default view (the rays to the CPU and the frame's ratio)")
        ->delimiter(',')
        ->check(CLI::Range(1.0, 1e9));
    m_sub->add_option("--singular", m_singular,
                      "Time the singular points' search on these gallery surfaces instead (records: Barth, Endrass, "
                      "Labs, Sarti, Togliatti, Kummer, Cayley); --repeat runs each (default 3)")
        ->delimiter(',');
  }

  int run() override {
    // Every name and degree checked before anything is measured (a typo is not found after a
    // minute of sweeping the degrees).
    if (!m_singular.empty()) return runSingularBench(m_singular, m_sub->count("--repeat") > 0 ? m_repeat : 3);
    std::vector<Scene> surfaces;
    for (const std::string& name : m_surfaces) surfaces.push_back(loadGallerySurface(name));
    const std::vector<int> degrees = parseList(m_degrees);
    for (int d : degrees)
      if (d < 1 || d > expr::kMaxDegree) throw UserError{kExitBadInput, "--degrees: each degree must be 1..40"};
    if (m_stage == "gpu") {
      GpuBenchOptions o;
      o.gl = m_gl;
      o.glDebug = m_glDebug;
      o.precisions = m_precision;
      o.rounds = m_rounds;
      o.tileSizes.clear();
      if (m_tiles != "off") o.tileSizes.push_back(0);
      if (m_tiles != "on") o.tileSizes.push_back(-1);
      o.frames = m_frames;
      o.sizes = splitSizes(m_gpuSizes);
      o.surfaces = m_surfaces;
      o.compositing = m_compositing;
      o.passes = m_passes;
      o.zooms = m_zooms;
      if (!m_sweep.empty()) o.sweep = parseList(m_sweep);
      for (int d : o.sweep)
        if (d < 1 || d > expr::kMaxDegree) throw UserError{kExitBadInput, "--sweep: each degree must be 1..40"};
      return runGpuBench(o);
    }
    m_sizeList = parseList(m_sizes);
    for (int s : m_sizeList)
      if (s < 1 || s > 4096) throw UserError{kExitBadInput, "--sizes: each size must be 1..4096"};
    std::printf("# surfcast bench --stage cpu: %u hardware threads; times in ms; F = %s, CPU stage median of %d\n",
                std::max(1u, std::thread::hardware_concurrency()), "formula at (d+1)^3 nodes", m_repeat);
    header("degree");
    for (int d : degrees) measure(std::to_string(d), compactTestScene(d));
    if (!surfaces.empty()) {
      std::printf("\n");
      header("surface");
      for (std::size_t i = 0; i < surfaces.size(); ++i) measure(m_surfaces[i], surfaces[i]);
    }
    return kExitOk;
  }

private:
  static std::vector<std::string> splitSizes(const std::string& s) {
    std::vector<std::string> out;
    std::size_t pos = 0;
    while (pos <= s.size()) {
      std::size_t end = s.find(',', pos);
      if (end == std::string::npos) end = s.size();
      std::string part = s.substr(pos, end - pos);
      if (part.find('x') == std::string::npos) part += "x" + part;
      out.push_back(part);
      pos = end + 1;
    }
    return out;
  }

  void header(const char* first) const {
    std::printf("%-22s %4s %6s %6s %9s %9s %9s", first, "deg", "nodes", "tape", "F", "G", "F+G");
    for (int s : m_sizeList) std::printf("  render%-4d", s);
    std::printf("\n");
  }

  void measure(const std::string& label, const Scene& scene) const {
    const CompiledScene c = compileScene(scene);
    const int d = c.bound.degree;
    const Camera cam = scene.effectiveCamera();
    const FrustumMap map(cam, scene.clip, 1.0);
    FrustumForm form;
    std::vector<double> f, g, fg;
    for (int r = 0; r < m_repeat; ++r) {
      form.compute(c.tape, map, d);
      f.push_back(form.timing().sampleSeconds);
      g.push_back(form.timing().coefficientSeconds);
      fg.push_back(form.timing().sampleSeconds + form.timing().coefficientSeconds);
    }
    std::printf("%-22s %4d %6d %6zu %9.4f %9.4f %9.4f", label.c_str(), d, (d + 1) * (d + 1) * (d + 1), c.tape.size(),
                1e3 * median(f), 1e3 * median(g), 1e3 * median(fg));
    CpuRenderer renderer;
    for (int size : m_sizeList) {
      RenderRequest req = sceneRequest(scene, c, size, size);
      req.threads = m_threads;
      const auto t0 = Clock::now();
      renderer.render(req);
      std::printf("  %10.1f", 1e3 * secondsSince(t0));
    }
    std::printf("\n");
    std::fflush(stdout);
  }

  std::string m_stage = "gpu";
  std::string m_gpuSizes = "512";
  std::string m_gl = "auto";
  bool m_glDebug = false;
  std::vector<std::string> m_precision{"auto"};
  int m_rounds = 1;
  bool m_passes = false;
  std::string m_tiles = "off";
  int m_frames = 10;
  std::string m_degrees = "2-40";
  std::string m_sweep;
  std::string m_sizes = "256,512";
  std::vector<std::string> m_surfaces{"barth-sextic", "endrass-octic", "sarti-dodecic"};
  std::vector<int> m_sizeList;
  int m_repeat = 50;
  int m_threads = 0;
  bool m_compositing = false;
  std::vector<double> m_zooms;
  std::vector<std::string> m_singular;
};

} // namespace

std::unique_ptr<Command> makeBenchCommand(CLI::App& parent) { return std::make_unique<BenchCommand>(parent); }

} // namespace sc::app
