// Reference images: every gallery surface rendered headless by the GPU renderer (EGL, llvmpipe
// in CI) at 256x256 and compared with tests/golden/NAME.png; the scenes with several or
// translucent surfaces (compositing) also by the CPU renderer, against tests/golden/cpu/NAME.png.
//
// Tolerances, with idiff's names (reproduce a failure with the idiff line it prints). The
// default (certified) renderer decides every hit exactly, so the images are deterministic:
// measured bit-identical (max difference 0 on all 49) between llvmpipe's 256-bit and 128-bit
// code paths (LP_NATIVE_VECTOR_WIDTH=128, the AVX vs SSE paths of other CPUs). What is left
// is shading, run in float and stored in 8 bits, which another LLVM may round differently:
//   kFail = 3/255: a pixel fails when a channel differs by more than this;
//   kFailPercent = 0.05: at most 33 of the 65536 pixels may fail (where the normal is
//     ill-conditioned, next to singular points);
//   kHardFail = 0.25: no pixel may differ by more, whatever the count: a wrong hit or miss, or
//     a wrong normal, moves a pixel by more than that.
// For scale: the same gallery through the float certified path (fp64 hidden), whose roots
// differ within the certified width, differs by up to 0.25% of pixels (sarti-dodecic) and by
// up to 0.62 at single pixels where the gradient vanishes (monoid-quintic): that is not this
// test's configuration.
// Regenerate the references with scripts/update-references (review them as an image diff).
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "core/image_compare.h"
#include "io/image_io.h"
#include "platform/context.h"
#include "render/cpu/cpu_renderer.h"
#include "render/gpu/gpu_renderer.h"
#include "support/gallery.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace sc {
namespace {

constexpr int kSize = 256;
constexpr double kFail = 3.0 / 255.0;
constexpr double kFailPercent = 0.05;
constexpr double kHardFail = 0.25;

// The gallery's scene files, counted apart from the loader, so that a surface the loader
// skipped cannot pass unnoticed.
std::size_t filesIn(const std::filesystem::path& dir, const std::string& extension) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.path().extension() == extension;
  return n;
}

TEST(Golden, GalleryMatchesTheReferenceImages) {
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the reference tests must run";
  const std::string renderer = platform::rendererString();
  const bool update = std::getenv("SURFCAST_UPDATE_REFERENCES") != nullptr;
  const std::filesystem::path refs = std::filesystem::path(SURFCAST_TESTS) / "golden";
  const std::filesystem::path out = std::filesystem::path(SURFCAST_TEST_OUTPUT) / "golden-out";
  std::filesystem::create_directories(out);
  GpuRenderer gpu;
  CpuRenderer cpu;
  std::size_t checked = 0, updated = 0, layered = 0;
  const std::vector<Scene> gallery = test::loadGallery();
  const auto check = [&](const Scene& scene, const Image& actual, const std::filesystem::path& dir,
                         const std::string& label) {
    const std::string reference = (dir / (scene.name + ".png")).string();
    if (update) {
      std::filesystem::create_directories(dir);
      io::writeImage(reference, actual, {{"surfcast:reference", label}});
      ++updated;
      return;
    }
    ASSERT_TRUE(std::filesystem::exists(reference)) << reference << " missing: run scripts/update-references";
    // Through the same 8-bit PNG round trip as the reference.
    const std::string stem = scene.name + (dir == refs ? "" : ".cpu");
    const std::string actualPath = (out / (stem + ".actual.png")).string();
    io::writeImage(actualPath, actual, {});
    const Image got = io::readImage(actualPath);
    const Image want = io::readImage(reference);
    const CompareResult r = compareImages(got, want, {kFail, kFailPercent, kHardFail});
    ++checked;
    std::printf("%-26s %-4s %7.3f%% over %.4f, max %.4f\n", scene.name.c_str(), dir == refs ? "gpu" : "cpu",
                r.failingPercent, kFail, r.maxDifference);
    if (r.passed) {
      std::filesystem::remove(actualPath);
      return;
    }
    const std::string diffPath = (out / (stem + ".diff.png")).string();
    io::writeImage(diffPath, differenceImage(got, want), {});
    ADD_FAILURE() << scene.name << ": " << r.failingPercent << "% of pixels differ by more than " << kFail
                  << " (allowed " << kFailPercent << "%); worst " << r.maxDifference << " at (" << r.worstX << ", "
                  << r.worstY << ") (cap " << kHardFail << "); renderer: " << label << "\n  actual " << actualPath
                  << "\n  diff   " << diffPath << "\n  reproduce: idiff -fail " << kFail << " -failpercent "
                  << kFailPercent << " -hardfail " << kHardFail << " " << actualPath << " " << reference;
  };
  for (const Scene& scene : gallery) {
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    RenderRequest req = test::galleryRequest(scene, tape, bound.degree, kSize);
    req.surfaceBuffers = false;
    req.shading = scene.shading;
    test::LayeredSurfaces surfaces;
    surfaces.addTo(scene, req);
    check(scene, gpu.render(req).color, refs, renderer);
    if (!scene.layered()) continue;
    ++layered;
    check(scene, cpu.render(req).color, refs / "cpu", "CPU renderer");
  }
  // Update mode never passes: a run with SURFCAST_UPDATE_REFERENCES set compared nothing.
  if (update)
    FAIL() << "updated " << updated << " reference images in " << refs.string()
           << " and compared none (SURFCAST_UPDATE_REFERENCES is set): review them as an image diff, then run the test "
              "without it";
  // The whole gallery, every reference, nothing else.
  EXPECT_EQ(gallery.size(), filesIn(std::filesystem::path(SURFCAST_ASSETS) / "surfaces", ".toml"));
  EXPECT_EQ(checked, gallery.size() + layered);
  EXPECT_GE(layered, 6u) << "the gallery's compositing scenes";
  EXPECT_EQ(filesIn(refs, ".png"), gallery.size())
      << "a reference image without a gallery surface in " << refs.string();
  EXPECT_EQ(filesIn(refs / "cpu", ".png"), layered)
      << "a CPU reference image without a compositing gallery scene in " << (refs / "cpu").string();
  std::printf("%zu reference images compared (fail %.4f, failpercent %.2f, hardfail %.2f); GL: %s\n", checked, kFail,
              kFailPercent, kHardFail, renderer.c_str());
}

} // namespace
} // namespace sc
