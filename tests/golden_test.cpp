// Reference images: every gallery surface rendered headless by the GPU renderer (EGL, llvmpipe
// in CI) at 256x256 and compared with tests/golden/NAME.png.
//
// Tolerances, with idiff's names (reproduce a failure with the idiff line it prints):
//   kFail = 3/255: a pixel fails when a channel differs by more than this. Not zero because
//     shading runs in float and is stored in 8 bits: llvmpipe on another CPU (AVX2 vs AVX-512
//     code paths) or another LLVM rounds differently by a level or two.
//   kFailPercent = 0.5: percent of pixels allowed to fail. Not zero because silhouette and
//     tangent-ray pixels, where the ray only grazes the surface, can flip between hit and miss
//     with the last bit of a float, moving a handful of pixels by a whole color.
// Regenerate the references with scripts/update-references (review them as an image diff).
#include "app/image_io.h"
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "core/image_compare.h"
#include "platform/context.h"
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
constexpr double kFailPercent = 0.5;

TEST(Golden, GalleryMatchesTheReferenceImages) {
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the reference tests must run";
  const std::string renderer = platform::rendererString();
  const bool update = std::getenv("SURFCAST_UPDATE_REFERENCES") != nullptr;
  const std::filesystem::path refs = std::filesystem::path(SURFCAST_TESTS) / "golden";
  const std::filesystem::path out = std::filesystem::path(SURFCAST_TEST_OUTPUT) / "golden-out";
  std::filesystem::create_directories(out);
  GpuRenderer gpu;
  int checked = 0;
  for (const Scene& scene : test::loadGallery()) {
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    RenderRequest req = test::galleryRequest(scene, tape, bound.degree, kSize);
    req.surfaceBuffers = false;
    req.shading = scene.shading;
    const Image actual = gpu.render(req).color;
    const std::string reference = (refs / (scene.name + ".png")).string();
    if (update) {
      app::writeImage(reference, actual, {{"surfcast:reference", renderer}});
      std::printf("updated %s\n", reference.c_str());
      continue;
    }
    ASSERT_TRUE(std::filesystem::exists(reference)) << reference << " missing: run scripts/update-references";
    // Through the same 8-bit PNG round trip as the reference.
    const std::string actualPath = (out / (scene.name + ".actual.png")).string();
    app::writeImage(actualPath, actual, {});
    const Image got = app::readImage(actualPath);
    const Image want = app::readImage(reference);
    const CompareResult r = compareImages(got, want, {kFail, kFailPercent});
    ++checked;
    if (r.passed) {
      std::filesystem::remove(actualPath);
      continue;
    }
    const std::string diffPath = (out / (scene.name + ".diff.png")).string();
    app::writeImage(diffPath, differenceImage(got, want), {});
    ADD_FAILURE() << scene.name << ": " << r.failingPercent << "% of pixels differ by more than " << kFail
                  << " (allowed " << kFailPercent << "%); worst " << r.maxDifference << " at (" << r.worstX << ", "
                  << r.worstY << "); GL: " << renderer << "\n  actual " << actualPath << "\n  diff   " << diffPath
                  << "\n  reproduce: idiff -fail " << kFail << " -failpercent " << kFailPercent << " " << actualPath << " "
                  << reference;
  }
  if (!update) std::printf("%d reference images compared (fail %.4f, failpercent %.1f); GL: %s\n", checked, kFail,
                           kFailPercent, renderer.c_str());
}

} // namespace
} // namespace sc
