#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/scene_options.h"
#include "core/frustum.h"
#include "core/frustum_form.h"
#include "platform/context.h"
#include "render/cpu/cpu_renderer.h"
#include "render/gpu/gpu_renderer.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

namespace sc::app {
namespace {

// A compact formula of exact degree d: x^d + y^d + z^d + xyz - 1 (a sphere for d = 2).
std::string compactFormula(int d) {
  if (d == 2) return "x^2+y^2+z^2-1";
  const std::string e = std::to_string(d);
  return "x^" + e + "+y^" + e + "+z^" + e + "+x*y*z-1";
}

// The compact formula of degree d as a scene, clip sphere 1.5 (both bench stages).
Scene compactScene(int d) {
  Scene s;
  s.name = "compact-" + std::to_string(d);
  s.formula = compactFormula(d);
  s.clip.radius = 1.5;
  return s;
}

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
    m_sub = parent.add_subcommand("bench", "Print timings: the GPU renderer (default) or the CPU stage and CPU renderer");
    m_sub->add_option("--stage", m_stage, "gpu: frames of a turning camera on the GPU renderer; cpu: F, G and the CPU renderer per degree")
        ->check(CLI::IsMember({"gpu", "cpu"}))
        ->capture_default_str();
    m_sub->add_option("--frames", m_frames, "GPU: frames of the turning camera per surface and size")->check(CLI::Range(1, 100000))->capture_default_str();
    m_sub->add_option("--gpu-sizes", m_gpuSizes, "GPU: image sizes, e.g. 512,1920x1080")->capture_default_str();
    m_sub->add_option("--precision", m_precision, "GPU: shader precision, auto (certified float), float or double (plain)")
        ->check(CLI::IsMember({"auto", "float", "double"}))
        ->capture_default_str();
    m_sub->add_option("--gl", m_gl, "GPU: GL context, auto, egl or osmesa")->check(CLI::IsMember({"auto", "egl", "osmesa"}))->capture_default_str();
    m_sub->add_option("--degrees", m_degrees, "Degrees of the compact test formula, e.g. 2-40")->capture_default_str();
    m_sub->add_option("--sweep", m_sweep, "GPU: also the compact formula at these degrees, e.g. 2-40 (empty: none)")->capture_default_str();
    m_sub->add_option("--sizes", m_sizes, "Image sizes for the CPU renderer, e.g. 256,512 (empty: none)")->capture_default_str();
    m_sub->add_option("--surfaces", m_surfaces, "Gallery surfaces to time as well")->delimiter(',');
    m_sub->add_option("--repeat", m_repeat, "Repetitions of the CPU stage (median)")->check(CLI::Range(1, 100000))->capture_default_str();
    m_sub->add_option("--threads", m_threads, "CPU renderer threads (0: all cores)")->check(CLI::Range(0, 256));
  }

  int run() override {
    if (m_stage == "gpu") return runGpu();
    m_sizeList = parseList(m_sizes);
    for (int s : m_sizeList)
      if (s < 1 || s > 4096) throw UserError{kExitBadInput, "--sizes: each size must be 1..4096"};
    std::printf("# surfcast bench --stage cpu: %u hardware threads; times in ms; F = %s, CPU stage median of %d\n",
                std::max(1u, std::thread::hardware_concurrency()), "formula at (d+1)^3 nodes", m_repeat);
    header("degree");
    for (int d : parseList(m_degrees)) {
      if (d < 1 || d > expr::kMaxDegree) throw UserError{kExitBadInput, "--degrees: each degree must be 1..40"};
      measure(std::to_string(d), compactScene(d));
    }
    if (!m_surfaces.empty()) {
      std::printf("\n");
      header("surface");
      for (const std::string& name : m_surfaces) measure(name, loadGallerySurface(name));
    }
    return kExitOk;
  }

private:
  // Frames of a camera turning once around the surface; the first frame (which compiles the
  // program and builds M, N) is reported apart, the rest as the steady state.
  int runGpu() {
    std::unique_ptr<platform::GlContext> context;
    try {
      context = platform::createHeadlessContext(m_gl == "egl" ? platform::Backend::Egl
                                                : m_gl == "osmesa" ? platform::Backend::OsMesa
                                                                   : platform::Backend::Auto);
    } catch (const platform::ContextError& e) {
      throw UserError{kExitNoRenderer, e.what()};
    }
    std::printf("# surfcast bench --stage gpu: %s via %s; %d frames of a turning camera; times in ms per frame\n",
                platform::rendererString().c_str(), context->backend().c_str(), m_frames);
    std::printf("%-20s %4s %10s %8s %8s %8s %8s %8s %9s %8s %9s %9s %8s\n", "surface", "deg", "size", "first", "F+G", "upload",
                "GPU", "frame", "readback", "FPS", "repaired", "undecided", "repair");
    try {
      benchGpu();
    } catch (const gl::GlError& e) {
      throw UserError{kExitNoRenderer, std::string("GPU renderer: ") + e.what()};
    }
    return kExitOk;
  }

  // The gallery surfaces, then the compact formula at each --sweep degree. "repaired" and
  // "undecided": the certified path's shares of the image's rays (GpuRenderer::repair), over
  // all frames; "repair": the ms of "GPU" spent reading the marks back and redoing those rays;
  // "-" where the precision does not certify.
  void benchGpu() {
    GpuRenderer renderer(parsePrecision(m_precision));
    for (const std::string& name : m_surfaces) benchGpuScene(renderer, loadGallerySurface(name));
    if (m_sweep.empty()) return;
    for (int d : parseList(m_sweep)) {
      if (d < 1 || d > expr::kMaxDegree) throw UserError{kExitBadInput, "--sweep: each degree must be 1..40"};
      const Scene s = compactScene(d);
      if (d > renderer.maxDegree()) {
        std::printf("%-20s %4d  above this GL driver's limit (%d): surfcast render uses the CPU renderer\n", s.name.c_str(), d,
                    renderer.maxDegree());
        continue;
      }
      benchGpuScene(renderer, s);
    }
  }

  void benchGpuScene(GpuRenderer& renderer, const Scene& scene) {
    const std::string& name = scene.name;
    {
      const CompiledScene c = compileScene(scene);
      for (const std::string& size : splitSizes(m_gpuSizes)) {
        SceneOptions so;
        so.size = size;
        int w = 0, h = 0;
        so.imageSize(w, h);
        RenderRequest req;
        req.formula = &c.tape;
        req.degree = c.bound.degree;
        req.clip = scene.clip;
        req.shading = scene.shading;
        req.width = w;
        req.height = h;
        const Camera base = scene.effectiveCamera();
        double first = 0, fg = 0, upload = 0, gpu = 0, readback = 0, repair = 0;
        RenderStats certified;
        for (int f = 0; f <= m_frames; ++f) {
          req.camera = base;
          const double angle = 2.0 * 3.14159265358979 * f / m_frames;
          const glm::dmat4 turn = glm::rotate(glm::dmat4(1.0), angle, base.up);
          req.camera.eye = base.target + glm::dvec3(turn * glm::dvec4(base.eye - base.target, 0.0));
          const auto t0 = std::chrono::steady_clock::now();
          const RenderResult r = renderer.render(req);
          const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (f == 0) {
            first = total;
            continue;
          }
          fg += r.stats.sampleSeconds + r.stats.coefficientSeconds;
          upload += r.stats.uploadSeconds;
          gpu += r.stats.gpuSeconds;
          readback += r.stats.readbackSeconds;
          repair += r.stats.repairSeconds;
          certified.rays += r.stats.rays;
          certified.repaired += r.stats.repaired;
          certified.undecided += r.stats.undecided;
        }
        const double n = m_frames;
        const double frame = (fg + upload + gpu) / n;
        std::printf("%-20s %4d %10s %8.1f %8.3f %8.3f %8.1f %8.1f %9.1f %8.1f", name.c_str(), c.bound.degree,
                    (std::to_string(w) + "x" + std::to_string(h)).c_str(), 1e3 * first, 1e3 * fg / n, 1e3 * upload / n,
                    1e3 * gpu / n, 1e3 * frame, 1e3 * readback / n, 1.0 / frame);
        if (renderer.certified())
          std::printf(" %8.3f%% %8.4f%% %8.1f\n", 100.0 * certified.repairedFraction(), 100.0 * certified.undecidedFraction(),
                      1e3 * repair / n);
        else
          std::printf(" %9s %9s %8s\n", "-", "-", "-");
        std::fflush(stdout);
      }
    }
  }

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
      RenderRequest req;
      req.formula = &c.tape;
      req.degree = d;
      req.camera = cam;
      req.clip = scene.clip;
      req.shading = scene.shading;
      req.width = req.height = size;
      req.threads = m_threads;
      const auto t0 = std::chrono::steady_clock::now();
      renderer.render(req);
      std::printf("  %10.1f", 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf("\n");
    std::fflush(stdout);
  }

  std::string m_stage = "gpu";
  std::string m_gpuSizes = "512";
  std::string m_gl = "auto";
  std::string m_precision = "auto";
  int m_frames = 10;
  std::string m_degrees = "2-40";
  std::string m_sweep;
  std::string m_sizes = "256,512";
  std::vector<std::string> m_surfaces{"barth-sextic", "endrass-octic", "sarti-dodecic"};
  std::vector<int> m_sizeList;
  int m_repeat = 50;
  int m_threads = 0;
};

} // namespace

std::unique_ptr<Command> makeBenchCommand(CLI::App& parent) { return std::make_unique<BenchCommand>(parent); }

} // namespace sc::app
