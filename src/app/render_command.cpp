#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/frame_sequence.h"
#include "app/memory_limit.h"
#include "app/render_session.h"
#include "app/scene_options.h"
#include "app/singular_progress.h"
#include "core/frustum.h"
#include "core/singular_marks.h"
#include "core/timing.h"
#include "io/image_io.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

namespace sc::app {
namespace {

// Relative error of the frustum form above which the picture may visibly suffer.
constexpr double kAccuracyWarning = 1e-7;

class RenderCommand : public Command {
public:
  explicit RenderCommand(CLI::App& parent) {
    m_sub = parent.add_subcommand("render", "Render a surface to an image file (headless)");
    m_scene.addTo(*m_sub);
    m_sub->add_option("-o,--output", m_output,
                      "Output image (.png, .exr, .tif or .jpg; - for standard output, as PNG); default NAME.png in "
                      "the current folder, NAME the scene's name as a plain file name (separators, control "
                      "characters and a leading dot replaced by _)");
    m_choice.renderer = defaultRenderer();
    m_sub
        ->add_option("--renderer", m_choice.renderer,
                     "Renderer: auto (the GPU where there is one; with only a software GL, whichever is "
                     "estimated faster for the image), gpu (GLSL, headless EGL or OSMesa) or cpu (certified double)")
        ->check(CLI::IsMember({"auto", "cpu", "gpu"}))
        ->capture_default_str();
    m_sub
        ->add_option("--precision", m_choice.precision,
                     "GPU shader precision: auto (certified: float, or double where fp64 is fast), float or double "
                     "(plain, uncertified)")
        ->check(CLI::IsMember({"auto", "float", "double"}))
        ->capture_default_str();
    m_sub->add_option("--gl", m_choice.gl, "GL context for the gpu renderer: auto (EGL, then OSMesa), egl, osmesa, or "
                                      "egl-es (OpenGL ES 3.0: the web page's shaders and textures, natively)")
        ->check(CLI::IsMember({"auto", "egl", "osmesa", "egl-es"}))
        ->capture_default_str();
    m_sub->add_option("--aa", m_aa, "Anti-aliasing: N x N samples per pixel (1..8)")
        ->check(CLI::Range(1, 8))
        ->capture_default_str()
        ->each([this](const std::string&) { m_aaGiven = true; });
    m_sub->add_option("--threads", m_threads, "CPU renderer threads (0: all cores)")->check(CLI::Range(0, 256));
    m_sub
        ->add_option("--memory-limit", m_memoryLimit,
                     "Refuse a render estimated to need more than this many GiB (default: 3/4 of the machine's "
                     "memory, or less in a container or under ulimit -v)")
        ->check(CLI::PositiveNumber);
    m_sub
        ->add_option("--aov", m_aov,
                     "Extra EXR channels: depth,position,normal (NaN where the ray misses); roots: Zk, Sk for every "
                     "crossing k < --layers (distance along the ray, surface index; NaN past the last)")
        ->delimiter(',')
        ->check(CLI::IsMember({"depth", "position", "normal", "roots"}));
    m_sub->add_option("--turntable", m_sequence.turntable, "Render N frames of a full turn to numbered files")
        ->check(CLI::Range(1, 1000000));
    m_sub->add_option("--animate", m_sequence.animate, "Animate a parameter over the frames: PARAM=FROM:TO");
    m_sub->add_option("--count", m_sequence.count, "Frames of an --animate sequence without --turntable")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    m_sub->add_option("--frames", m_sequence.frames, "Render only frames A-B (0-based, inclusive) of the sequence");
    m_sub->add_flag("--overwrite", m_sequence.overwrite, "Re-render frames whose files exist (default: keep them)");
    m_sub->add_flag("--singular", m_singular,
                    "Mark the first surface's real singular points (surfcast singular): a disc per point in its "
                    "kind's colour (node red, isolated yellow, cusp cyan, degenerate magenta), a ring where the "
                    "surface hides it, curves of singular points as green dots; the count goes into the metadata");
    m_sub->add_flag("-v,--verbose", m_verbose, "Print the degree, timings and GL renderer");
    m_sub->add_flag("--gl-debug", m_choice.glDebug, "Print the GL driver's debug messages (KHR_debug) on stderr");
  }

  int run() override {
    m_choice.countHalves = m_verbose;
    // Options that only the GPU renderer reads: given, auto means the GPU.
    m_choice.glOptionsGiven = m_sub->count("--gl") + m_sub->count("--precision") + m_sub->count("--gl-debug") > 0;
    const Scene scene = m_scene.resolve();
    int width = 0, height = 0;
    m_scene.imageSize(width, height);
    const std::string output = m_output.empty() ? plainFileName(scene.name) + ".png" : m_output;
    io::checkWritable(output);
    const bool toStandardOutput = output == io::kStandardOutput;
    if (!m_sequence.active())
      for (const char* option : {"--frames", "--count", "--overwrite"})
        if (m_sub->count(option) > 0)
          throw UserError{kExitBadInput, std::string(option) +
                                             " applies to a sequence of frames: add --turntable N or --animate P=A:B"};
    if (toStandardOutput && m_sequence.active())
      throw UserError{kExitBadInput, "-o -: a sequence of frames needs a file name pattern, e.g. -o frame-####.png"};
    if (!m_aov.empty() && !output.ends_with(".exr"))
      throw UserError{kExitBadInput, "--aov writes extra channels that only EXR holds: use -o NAME.exr"};
    if (!m_scene.from.empty() && !m_aaGiven) m_aa = m_scene.recordedAntialiasing(m_aa);
    if (!m_scene.from.empty()) m_scene.applyRecordedLayers();
    if (!m_sequence.active()) {
      const CompiledScene compiled = compile(scene); // a bad formula fails before GL
      checkMemoryFor(scene, compiled, width, height);
      RenderSession session(m_choice);
      renderOne(session, scene, compiled, width, height, output);
      if (!toStandardOutput) std::cout << output << "\n"; // the image is on standard output otherwise
      return kExitOk;
    }
    return renderSequence(scene, width, height, output);
  }

private:
  // Renders the frames of a turntable or animation; frames that exist already are kept unless
  // --overwrite, so an interrupted run resumes where it stopped.
  int renderSequence(const Scene& scene, int width, int height, const std::string& output) {
    const FrameSequence seq(m_sequence, output);
    if (!seq.parameter().empty()) checkParameterName(scene, seq.parameter(), "--animate '" + m_sequence.animate + "'");
    std::optional<CompiledScene> first = compile(seq.frameScene(scene, seq.first())); // fails before GL
    checkMemoryFor(scene, *first, width, height);
    m_choice.frames = seq.last() - seq.first() + 1;
    RenderSession session(m_choice);
    ProgressBar bar(m_choice.frames);
    const auto t0 = Clock::now();
    int rendered = 0, skipped = 0;
    for (int f = seq.first(); f <= seq.last(); ++f) {
      const std::string path = seq.path(f);
      if (!m_sequence.overwrite && std::filesystem::exists(path)) {
        ++skipped;
      } else {
        const Scene frame = seq.frameScene(scene, f);
        const CompiledScene compiled = f == seq.first() && first ? std::move(*first) : compile(frame);
        renderOne(session, frame, compiled, width, height, path, seq.last() > seq.first());
        ++rendered;
      }
      const double elapsed = secondsSince(t0);
      bar.update(f - seq.first() + 1, rendered ? elapsed / rendered : 0.0);
    }
    std::cout << seq.path(seq.first()) << " .. " << seq.path(seq.last()) << " (" << rendered << " rendered, " << skipped
              << " existing kept)\n";
    return kExitOk;
  }

  // The scene's formulas for this command: every crossing where the roots AOV is asked for, and
  // the exact degree at the batch budget (no one is typing).
  CompiledScene compile(const Scene& scene) const {
    return compileScene(scene, wants("roots"), expr::kBatchExpansionBudget);
  }

  // What renderOne asks the renderer for (and what the memory estimate is taken of).
  RenderRequest requestFor(const Scene& scene, const CompiledScene& compiled, int width, int height) const {
    RenderRequest req = sceneRequest(scene, compiled, width, height);
    req.supersampling = m_aa;
    req.threads = m_threads;
    req.surfaceBuffers = !m_aov.empty();
    req.layers = m_scene.layers;
    req.rootLayers = wants("roots");
    return req;
  }

  // Before any GL context or buffer: the render's estimate against the memory limit.
  void checkMemoryFor(const Scene& scene, const CompiledScene& compiled, int width, int height) const {
    checkMemory(requestFor(scene, compiled, width, height), m_choice.renderer != "cpu",
                static_cast<int>(channelNames().size()), m_memoryLimit);
  }

  void renderOne(RenderSession& session, const Scene& scene, const CompiledScene& compiled, int width, int height,
                 const std::string& output, bool frameOfSequence = false) {
    RenderRequest req = requestFor(scene, compiled, width, height);
    req.frameOfSequence = frameOfSequence;
    const RenderResult result = session.render(req);
    io::Metadata metadata = renderMetadata(scene, compiled.degree, width, height, m_aa, session.used(), m_scene.layers);
    if (!session.autoChoice().empty()) metadata.emplace_back("surfcast:renderer-choice", session.autoChoice());
    Image color = result.color;
    if (m_singular) markSingularPoints(compiled, req, color, metadata);
    io::writeImage(output, m_aov.empty() ? color : withAovs(result, color), metadata, channelNames());
    if (result.stats.estimatedRelativeError > kAccuracyWarning)
      std::fprintf(stderr,
                   "surfcast: warning: at degree %d the frustum form is accurate only to ~%.0e relative here "
                   "(double precision limit); the image may show noise\n",
                   compiled.degree, result.stats.estimatedRelativeError);
    if (m_verbose)
      std::fprintf(
          stderr,
          "surfcast: %s degree %d, %dx%d, F %.3f ms, G %.3f ms, upload %.2f ms, GPU %.1f ms%s, rays %.1f ms (%s)\n",
          scene.name.c_str(), compiled.degree, width, height, 1e3 * result.stats.sampleSeconds,
          1e3 * result.stats.coefficientSeconds, 1e3 * result.stats.uploadSeconds, 1e3 * result.stats.gpuSeconds,
          result.stats.gpuFirstUse
              ? " (first use: includes building the shader programs; surfcast bench gives steady frames)"
              : "",
          1e3 * result.stats.raySeconds, session.description().c_str());
    if (m_verbose && !session.autoChoice().empty())
      std::fprintf(stderr, "surfcast: renderer %s\n", session.autoChoice().c_str());
    if (m_verbose && result.stats.certified) {
      std::fprintf(stderr, "surfcast: certified%s: %lld rays, %.4f%% repaired in higher precision, %.4f%% undecided",
                   session.used() == "gpu" ? (result.stats.certifiedInDouble ? " in double" : " in float") : "",
                   result.stats.rays, 100.0 * result.stats.repairedFraction(),
                   100.0 * result.stats.undecidedFraction());
      if (result.stats.halves > 0)
        std::fprintf(stderr, ", %.4f%% decided on the halves of their band window",
                     100.0 * result.stats.halvesFraction());
      if (result.stats.formulaNormals > 0)
        std::fprintf(stderr, ", %lld normals from the formula (the frustum form's were not certain)",
                     result.stats.formulaNormals);
      // Counted by the CPU renderer only.
      if (result.stats.rootSteps > 0)
        std::fprintf(stderr, ", %.2f subdivision steps a ray",
                     static_cast<double>(result.stats.rootSteps) / static_cast<double>(result.stats.rays));
      std::fprintf(stderr, "\n");
    }
    if (m_verbose && req.compositing() && result.stats.layersFound > 0) // counted by the CPU renderer
      std::fprintf(stderr, "surfcast: %zu surface%s, up to %d layers: %.2f crossings a hit pixel, %lld touching\n",
                   req.surfaces.size(), req.surfaces.size() == 1 ? "" : "s", req.layers,
                   result.stats.hits > 0
                       ? static_cast<double>(result.stats.layersFound) / static_cast<double>(result.stats.hits)
                       : 0.0,
                   result.stats.touching);
  }

  // --singular: the first surface's singular points in the clip volume, drawn on the picture
  // (core/singular_marks.h); the counts in the metadata (surfcast:singular) and on stderr.
  void markSingularPoints(const CompiledScene& compiled, const RenderRequest& req, Image& color,
                          io::Metadata& metadata) const {
    if (compiled.bound.degree < 2) throw UserError{kExitBadInput, "--singular: a surface of degree 1 has no singular points"};
    const expr::ExpansionResult ex = expr::expandDegree(compiled.bound.folded, expr::kBatchExpansionBudget);
    if (!ex.complete) throw UserError{kExitBadInput, "--singular: the formula is too large to expand for the search"};
    SingularOptions options;
    options.progress = singularProgressOnStderr(0.0);
    options.tape = &compiled.tape;
    const SingularReport report = singularPointsIn(ex.terms, compiled.bound.degree, req.clip, options);
    endSingularProgress();
    const ImageView view = imageView(req.camera, req.width, req.height);
    const FrustumMap map(view.camera, req.clip, view.aspect);
    const std::vector<SingularMark> marks = singularMarks(report, compiled.tape, map, req.width, req.height);
    drawSingularMarks(color, marks, singularMarkRadius(req.width, req.height));
    metadata.emplace_back("surfcast:singular", report.summary());
    std::size_t hidden = 0, shown = 0;
    for (const SingularMark& m : marks)
      if (!m.curve) (m.visible ? shown : hidden) += 1;
    std::fprintf(stderr, "surfcast: %s (%zu in the picture: %zu visible, %zu hidden)\n", report.summary().c_str(),
                 shown + hidden, shown, hidden);
  }

  // RGBA followed by the requested AOVs, in the order depth, position, normal.
  std::vector<std::string> channelNames() const {
    std::vector<std::string> names{"R", "G", "B", "A"};
    if (wants("depth")) names.push_back("Z");
    if (wants("position")) names.insert(names.end(), {"P.x", "P.y", "P.z"});
    if (wants("normal")) names.insert(names.end(), {"N.x", "N.y", "N.z"});
    if (wants("roots")) {
      for (int k = 0; k < m_scene.layers; ++k) names.push_back("Z" + std::to_string(k));
      for (int k = 0; k < m_scene.layers; ++k) names.push_back("S" + std::to_string(k));
    }
    return names;
  }

  bool wants(const char* aov) const { return std::find(m_aov.begin(), m_aov.end(), aov) != m_aov.end(); }

  Image withAovs(const RenderResult& r, const Image& color) const {
    const int channels = static_cast<int>(channelNames().size());
    Image out(r.color.width, r.color.height, channels);
    const SurfaceBuffers& sb = r.surface;
    for (int y = 0; y < out.height; ++y)
      for (int x = 0; x < out.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * out.width + x;
        float* o = out.at(x, y);
        const float* c = color.at(x, y);
        int k = 0;
        for (; k < 4; ++k) o[k] = c[k];
        if (wants("depth")) o[k++] = static_cast<float>(sb.depth[i]);
        if (wants("position"))
          for (int a = 0; a < 3; ++a) o[k++] = static_cast<float>(sb.position[3 * i + a]);
        if (wants("normal"))
          for (int a = 0; a < 3; ++a) o[k++] = static_cast<float>(sb.normal[3 * i + a]);
        if (!wants("roots")) continue;
        const std::size_t layers = static_cast<std::size_t>(sb.layers);
        for (std::size_t l = 0; l < layers; ++l) o[k++] = static_cast<float>(sb.layerDepth[i * layers + l]);
        for (std::size_t l = 0; l < layers; ++l) o[k++] = static_cast<float>(sb.layerSurface[i * layers + l]);
      }
    return out;
  }

  SceneOptions m_scene;
  std::string m_output;
  std::vector<std::string> m_aov;
  RendererChoice m_choice;
  SequenceOptions m_sequence;
  int m_aa = 1;
  bool m_aaGiven = false;
  int m_threads = 0;
  double m_memoryLimit = 0.0; // GiB; 0: memoryLimit()'s default
  bool m_verbose = false;
  bool m_singular = false;
};

} // namespace

std::unique_ptr<Command> makeRenderCommand(CLI::App& parent) { return std::make_unique<RenderCommand>(parent); }

} // namespace sc::app
