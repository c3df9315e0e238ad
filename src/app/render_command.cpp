#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/image_io.h"
#include "app/scene_options.h"
#include "core/frustum.h"
#include "platform/context.h"
#include "render/cpu/cpu_renderer.h"
#include "render/gpu/gpu_renderer.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace sc::app {
namespace {

// Relative error of the frustum form above which the picture may visibly suffer.
constexpr double kAccuracyWarning = 1e-7;

class RenderCommand : public Command {
public:
  explicit RenderCommand(CLI::App& parent) {
    m_sub = parent.add_subcommand("render", "Render a surface to an image file (headless)");
    m_scene.addTo(*m_sub);
    m_sub->add_option("-o,--output", m_output, "Output image (.png or .exr); default NAME.png");
    m_sub->add_option("--renderer", m_renderer, "Renderer: gpu (GLSL, headless EGL or OSMesa) or cpu (double precision)")
        ->check(CLI::IsMember({"cpu", "gpu"}))
        ->capture_default_str();
    m_sub->add_option("--precision", m_precision, "GPU shader precision: auto (float to degree 8, then double), float or double")
        ->check(CLI::IsMember({"auto", "float", "double"}))
        ->capture_default_str();
    m_sub->add_option("--gl", m_gl, "GL context for the gpu renderer: auto (EGL, then OSMesa), egl or osmesa")
        ->check(CLI::IsMember({"auto", "egl", "osmesa"}))
        ->capture_default_str();
    m_sub->add_option("--aa", m_aa, "Anti-aliasing: N x N samples per pixel (1..8)")->check(CLI::Range(1, 8))->capture_default_str();
    m_sub->add_option("--threads", m_threads, "CPU renderer threads (0: all cores)")->check(CLI::Range(0, 256));
    m_sub->add_option("--aov", m_aov, "Extra EXR channels: depth,position,normal (NaN where the ray misses)")->delimiter(',')
        ->check(CLI::IsMember({"depth", "position", "normal"}));
    m_sub->add_flag("-v,--verbose", m_verbose, "Print the degree, timings and GL renderer");
  }

  int run() override {
    const Scene scene = m_scene.resolve();
    int width = 0, height = 0;
    m_scene.imageSize(width, height);
    const std::string output = m_output.empty() ? scene.name + ".png" : m_output;
    checkWritable(output);
    if (!m_aov.empty() && !output.ends_with(".exr"))
      throw UserError{kExitBadInput, "--aov writes extra channels that only EXR holds: use -o NAME.exr"};
    const CompiledScene compiled = compileScene(scene);

    RenderRequest req;
    req.formula = &compiled.tape;
    req.degree = compiled.bound.degree;
    req.camera = *scene.camera;
    req.clip = scene.clip;
    req.shading = scene.shading;
    req.width = width;
    req.height = height;
    req.supersampling = m_aa;
    req.threads = m_threads;
    req.surfaceBuffers = !m_aov.empty();
    RenderResult result;
    std::string rendererName = "cpu";
    try {
      result = m_renderer == "gpu" ? renderGpu(req, rendererName) : CpuRenderer().render(req);
    } catch (const platform::ContextError& e) {
      throw UserError{kExitNoRenderer, e.what()};
    } catch (const gl::GlError& e) {
      throw UserError{kExitNoRenderer, std::string("GPU renderer: ") + e.what()};
    } catch (const CameraError& e) {
      throw UserError{kExitBadInput, std::string("camera: ") + e.what()};
    } catch (const std::invalid_argument& e) {
      throw UserError{kExitBadInput, e.what()};
    }
    writeImage(output, m_aov.empty() ? result.color : withAovs(result), metadata(scene, compiled, width, height), channelNames());
    if (result.stats.estimatedRelativeError > kAccuracyWarning)
      std::fprintf(stderr,
                   "surfcast: warning: at degree %d the frustum form is accurate only to ~%.0e relative here "
                   "(double precision limit); the image may show noise\n",
                   compiled.bound.degree, result.stats.estimatedRelativeError);
    if (m_verbose)
      std::fprintf(stderr, "surfcast: %s degree %d, %dx%d, F %.3f ms, G %.3f ms, upload %.2f ms, GPU %.1f ms, rays %.1f ms (%s)\n",
                   scene.name.c_str(), compiled.bound.degree, width, height, 1e3 * result.stats.sampleSeconds,
                   1e3 * result.stats.coefficientSeconds, 1e3 * result.stats.uploadSeconds, 1e3 * result.stats.gpuSeconds,
                   1e3 * result.stats.raySeconds, rendererName.c_str());
    std::cout << output << "\n";
    return kExitOk;
  }

private:
  RenderResult renderGpu(const RenderRequest& req, std::string& rendererName) const {
    const platform::Backend backend = m_gl == "egl" ? platform::Backend::Egl
                                      : m_gl == "osmesa" ? platform::Backend::OsMesa
                                                         : platform::Backend::Auto;
    const auto context = platform::createHeadlessContext(backend);
    rendererName = "gpu: " + context->backend() + ", " + platform::rendererString();
    GpuRenderer renderer(parsePrecision(m_precision));
    if (req.degree > renderer.maxDegree()) {
      std::fprintf(stderr, "surfcast: warning: %s renders degrees up to %d only; degree %d uses the CPU renderer\n",
                   platform::rendererString().c_str(), renderer.maxDegree(), req.degree);
      rendererName = "cpu (GPU driver limit)";
      return CpuRenderer().render(req);
    }
    return renderer.render(req);
  }

  // RGBA followed by the requested AOVs, in the order depth, position, normal.
  std::vector<std::string> channelNames() const {
    std::vector<std::string> names{"R", "G", "B", "A"};
    if (wants("depth")) names.push_back("Z");
    if (wants("position")) names.insert(names.end(), {"P.x", "P.y", "P.z"});
    if (wants("normal")) names.insert(names.end(), {"N.x", "N.y", "N.z"});
    return names;
  }

  bool wants(const char* aov) const { return std::find(m_aov.begin(), m_aov.end(), aov) != m_aov.end(); }

  Image withAovs(const RenderResult& r) const {
    const int channels = static_cast<int>(channelNames().size());
    Image out(r.color.width, r.color.height, channels);
    const SurfaceBuffers& sb = r.surface;
    for (int y = 0; y < out.height; ++y)
      for (int x = 0; x < out.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * out.width + x;
        float* o = out.at(x, y);
        const float* c = r.color.at(x, y);
        int k = 0;
        for (; k < 4; ++k) o[k] = c[k];
        if (wants("depth")) o[k++] = static_cast<float>(sb.depth[i]);
        if (wants("position"))
          for (int a = 0; a < 3; ++a) o[k++] = static_cast<float>(sb.position[3 * i + a]);
        if (wants("normal"))
          for (int a = 0; a < 3; ++a) o[k++] = static_cast<float>(sb.normal[3 * i + a]);
      }
    return out;
  }

  Metadata metadata(const Scene& scene, const CompiledScene& compiled, int width, int height) const {
    return {
        {"surfcast:scene", sceneToToml(scene)},
        {"surfcast:size", std::to_string(width) + "x" + std::to_string(height)},
        {"ImageDescription", scene.title.empty() ? scene.formula : scene.title + ": " + scene.formula},
        {"surfcast:name", scene.name},
        {"surfcast:formula", scene.formula},
        {"surfcast:parameters", describeParameters(scene)},
        {"surfcast:degree", std::to_string(compiled.bound.degree)},
        {"surfcast:camera", describeCamera(*scene.camera)},
        {"surfcast:clip", describeClip(scene.clip)},
        {"surfcast:renderer", m_renderer},
    };
  }

  SceneOptions m_scene;
  std::string m_output;
  std::vector<std::string> m_aov;
  std::string m_renderer = "gpu";
  std::string m_gl = "auto";
  std::string m_precision = "auto";
  int m_aa = 1;
  int m_threads = 0;
  bool m_verbose = false;
};

} // namespace

std::unique_ptr<Command> makeRenderCommand(CLI::App& parent) { return std::make_unique<RenderCommand>(parent); }

} // namespace sc::app
