// All crossings and compositing (RenderRequest::surfaces), both renderers:
// - crossings of nested spheres (perspective) and of a torus seen along its axis (orthographic),
//   whose distances along the ray are known in closed form: every Zk within 1e-6 R on the CPU and
//   1e-3 R on the GPU, on every pixel away from a silhouette;
// - the count and the positions of all crossings against the exact all-roots oracle
//   (support/exact_oracle.h) on 10 gallery surfaces at 128², on every unambiguous pixel;
// - compositing: an opaque scene drawn by the compositing path is bit for bit the first-root
//   image (but for 8-bit rounding at the repaired pixels where the GPU certifies in float), and two identical surfaces
//   at opacity a are one at 1 - (1 - a)^2 (the closed form of the blend: a c + (1 - a) a c), the pixel values checked
//   against that blend too;
// - translucent gallery surfaces, and gallery surfaces with an opaque sphere: the GPU's certified
//   compositing (and nearest-root passes) leave the CPU at most 2% of the rays, with fp64 and
//   without.
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "core/frustum.h"
#include "core/scene.h"
#include "render/cpu/cpu_renderer.h"
#include "support/exact_oracle.h"
#include "support/gallery.h"
#ifdef SURFCAST_TEST_GPU
#include "platform/context.h"
#include "render/gpu/gpu_renderer.h"
#endif

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace sc {
namespace {

constexpr double kCpuTolerance = 1e-6; // of R, the clip radius
constexpr double kGpuTolerance = 1e-3;
constexpr double kSilhouetteMargin = 0.02; // in world units, for the closed forms' "away from a silhouette"

// A shaded colour against its closed form, for the renderer of depth tolerance `tolerance`:
// the renderers' normals come from G (CPU: double, ~1e-12; GPU: float, ~1e-6) and the GPU's
// targets may be 8-bit (2/255: one level of rounding each way).
double shadedTolerance(double tolerance) { return tolerance == kCpuTolerance ? 1e-6 : 2.0 / 255.0; }

struct Compiled {
  expr::BoundFormula bound;
  expr::Tape tape;
};

std::unique_ptr<Compiled> compile(const std::string& formula) {
  auto c = std::make_unique<Compiled>();
  c->bound = expr::compileFormula(formula, {});
  c->tape = expr::Tape(c->bound.folded);
  return c;
}

RenderRequest layeredRequest(const std::vector<const Compiled*>& surfaces, double opacity, const Camera& camera,
                             const ClipVolume& clip, int size) {
  RenderRequest req;
  req.camera = camera;
  req.clip = clip;
  req.width = req.height = size;
  req.surfaceBuffers = true;
  req.rootLayers = true;
  req.layers = kDefaultLayers;
  req.degree = 1;
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    req.surfaces.push_back(
        RenderSurface{&surfaces[s]->tape, static_cast<int>(s), req.shading.front, req.shading.back, opacity});
    req.degree = std::max(req.degree, surfaces[s]->bound.degree);
  }
  req.formula = req.surfaces.front().formula;
  return req;
}

// The renderers under test: the CPU one, and with GL the GPU one.
struct Renderers {
  CpuRenderer cpu;
#ifdef SURFCAST_TEST_GPU
  std::unique_ptr<platform::GlContext> context = platform::createHeadlessContext();
  GpuRenderer gpu;
#endif
  // f(name, render, tolerance in R) for each renderer.
  void
  each(const std::function<void(const char*, const std::function<RenderResult(const RenderRequest&)>&, double)>& f) {
    f(
        "cpu", [this](const RenderRequest& r) { return cpu.render(r); }, kCpuTolerance);
#ifdef SURFCAST_TEST_GPU
    context->makeCurrent();
    f(
        "gpu", [this](const RenderRequest& r) { return gpu.render(r); }, kGpuTolerance);
#endif
  }
};

Renderers& renderers() {
  static Renderers r;
  return r;
}

bool usesDoubleOnGpu() {
#ifdef SURFCAST_TEST_GPU
  return renderers().gpu.usesDouble(6);
#else
  return false;
#endif
}

// The ray of pixel (p, q) of a size x size image: from the eye along the unit direction, with
// b = eye · direction and its closest distance to the origin (for spheres about the origin).
struct PixelRay {
  glm::dvec3 eye, direction;
  double b, closest;
};

PixelRay pixelRay(const FrustumMap& map, int p, int q, int size) {
  const double u = (p + 0.5) / size, v = (q + 0.5) / size;
  const glm::dvec3 e = map.eye();
  const glm::dvec3 d = glm::normalize(map.worldFromFrustum(u, v, 1.0) - map.worldFromFrustum(u, v, 0.0));
  const double b = glm::dot(e, d);
  return {e, d, b, std::sqrt(std::max(0.0, glm::dot(e, e) - b * b))};
}

struct Crossing {
  double depth;
  int surface;
};

// Compares a pixel's crossings with the expected ones; returns the largest depth error, or
// infinity where the counts or the surfaces differ.
double crossingError(const SurfaceBuffers& sb, std::size_t i, const std::vector<Crossing>& expected) {
  const std::size_t layers = static_cast<std::size_t>(sb.layers);
  double worst = 0.0;
  for (std::size_t k = 0; k < layers; ++k) {
    const double z = sb.layerDepth[i * layers + k], s = sb.layerSurface[i * layers + k];
    if (k >= expected.size()) {
      if (!std::isnan(z)) return INFINITY;
      continue;
    }
    if (std::isnan(z) || s != expected[k].surface) return INFINITY;
    worst = std::max(worst, std::fabs(z - expected[k].depth));
  }
  return worst;
}

TEST(Layers, NestedSpheresCrossingsInClosedForm) {
  const double radii[] = {1.0, 0.6, 0.3};
  std::vector<std::unique_ptr<Compiled>> owned;
  std::vector<const Compiled*> surfaces;
  for (double r : radii) {
    owned.push_back(compile("x^2+y^2+z^2-" + std::to_string(r * r)));
    surfaces.push_back(owned.back().get());
  }
  ClipVolume clip;
  clip.radius = 1.3;
  const Camera camera = defaultCamera(clip);
  const int size = 64;
  const RenderRequest req = layeredRequest(surfaces, 0.5, camera, clip, size);
  const FrustumMap map(camera, clip, 1.0);
  renderers().each([&](const char* name, const auto& render, double tolerance) {
    const RenderResult r = render(req);
    int checked = 0, wrong = 0;
    double worst = 0.0;
    for (int q = 0; q < size; ++q)
      for (int p = 0; p < size; ++p) {
        const PixelRay ray = pixelRay(map, p, q, size);
        const double b = ray.b, closest = ray.closest;
        bool nearSilhouette = false;
        std::vector<Crossing> front, back;
        for (int s = 0; s < 3; ++s) {
          nearSilhouette = nearSilhouette || std::fabs(closest - radii[s]) < kSilhouetteMargin;
          if (closest >= radii[s]) continue;
          const double h = std::sqrt(radii[s] * radii[s] - closest * closest);
          front.push_back({-b - h, s});
          back.insert(back.begin(), Crossing{-b + h, s});
        }
        if (nearSilhouette) continue;
        front.insert(front.end(), back.begin(), back.end());
        ++checked;
        const double err = crossingError(r.surface, static_cast<std::size_t>(q) * size + p, front);
        wrong += !(err <= tolerance * clip.radius);
        if (std::isfinite(err)) worst = std::max(worst, err);
      }
    std::printf("%s: nested spheres, %d pixels, %d wrong, largest Zk error %.2e R\n", name, checked, wrong,
                worst / clip.radius);
    EXPECT_GT(checked, size * size / 2);
    EXPECT_EQ(wrong, 0) << name;
  });
}

// Roots of even multiplicity: (x²+y²+z²−1)² touches zero where the sphere is, without a sign
// change. Each counts once (two per ray through the sphere) and is flagged; its position is
// that of a double root, ~sqrt(rounding) (1e-4 R here).
TEST(Layers, TouchingRootsCountOnceAndAreFlagged) {
  const auto squared = compile("(x^2+y^2+z^2-1)^2");
  ClipVolume clip;
  clip.radius = 1.3;
  const Camera camera = defaultCamera(clip);
  const int size = 48;
  const RenderRequest req = layeredRequest({squared.get()}, 0.5, camera, clip, size);
  const FrustumMap map(camera, clip, 1.0);
  renderers().each([&](const char* name, const auto& render, double) {
    const RenderResult r = render(req);
    int checked = 0, wrong = 0;
    for (int q = 0; q < size; ++q)
      for (int p = 0; p < size; ++p) {
        const PixelRay ray = pixelRay(map, p, q, size);
        const double b = ray.b, closest = ray.closest;
        if (std::fabs(closest - 1.0) < 0.05) continue;
        std::vector<Crossing> expected;
        if (closest < 1.0) {
          const double h = std::sqrt(1.0 - closest * closest);
          expected = {{-b - h, 0}, {-b + h, 0}};
        }
        ++checked;
        wrong += !(crossingError(r.surface, static_cast<std::size_t>(q) * size + p, expected) <= 1e-4 * clip.radius);
      }
    std::printf("%s: squared sphere, %d pixels, %d wrong, %lld touching, %lld undecided\n", name, checked, wrong,
                r.stats.touching, r.stats.undecided);
    EXPECT_EQ(wrong, 0) << name;
    EXPECT_GT(r.stats.touching, 0) << name << ": touching roots are flagged";
  });
}

TEST(Layers, TorusAlongItsAxisInClosedForm) {
  // Seen along z, orthographic: the ray through (x, y) with ρ = |(x, y)| crosses at
  // z = ±sqrt(r² − (ρ − R)²), from (x² + y² + z² + R² − r²)² = 4 R² (x² + y²).
  const double bigR = 0.8, r = 0.35;
  const auto torus = compile("(x^2+y^2+z^2+0.64-0.1225)^2-4*0.64*(x^2+y^2)");
  ClipVolume clip;
  clip.radius = 1.3;
  Camera camera = defaultCamera(clip, Projection::Orthographic, 30.0);
  camera.eye = {0.0, 0.0, 5.0};
  camera.target = {0.0, 0.0, 0.0};
  camera.up = {0.0, 1.0, 0.0};
  const int size = 64;
  const RenderRequest req = layeredRequest({torus.get()}, 1.0, camera, clip, size);
  const FrustumMap map(camera, clip, 1.0);
  renderers().each([&](const char* name, const auto& render, double tolerance) {
    const RenderResult res = render(req);
    int checked = 0, wrong = 0;
    double worst = 0.0;
    for (int q = 0; q < size; ++q)
      for (int p = 0; p < size; ++p) {
        const glm::dvec3 at = map.worldFromFrustum((p + 0.5) / size, (q + 0.5) / size, 0.0);
        const double rho = std::hypot(at.x, at.y);
        if (std::fabs(std::fabs(rho - bigR) - r) < kSilhouetteMargin) continue;
        std::vector<Crossing> expected;
        if (std::fabs(rho - bigR) < r) {
          const double h = std::sqrt(r * r - (rho - bigR) * (rho - bigR));
          expected = {{camera.eye.z - h, 0}, {camera.eye.z + h, 0}};
        }
        ++checked;
        const double err = crossingError(res.surface, static_cast<std::size_t>(q) * size + p, expected);
        wrong += !(err <= tolerance * clip.radius);
        if (std::isfinite(err)) worst = std::max(worst, err);
      }
    std::printf("%s: torus, %d pixels, %d wrong, largest Zk error %.2e R\n", name, checked, wrong, worst / clip.radius);
    EXPECT_GT(checked, size * size / 2);
    EXPECT_EQ(wrong, 0) << name;
  });
}

TEST(Layers, OpaqueSceneIsTheFirstRootImage) {
  for (const Scene& scene : test::loadGallery()) {
    if (scene.name != "barth-sextic" && scene.name != "kummer-quartic" && scene.name != "clebsch-cubic") continue;
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    RenderRequest plain = test::galleryRequest(scene, tape, bound.degree, 96);
    plain.surfaceBuffers = false;
    plain.shading = scene.shading;
    RenderRequest layered = plain;
    layered.surfaces.push_back(RenderSurface{&tape, 0, scene.shading.front, scene.shading.back, 1.0});
    renderers().each([&](const char* name, const auto& render, double) {
      const RenderResult a = render(plain), b = render(layered);
      // Bit for bit, but where the GPU certifies in float: the rays its pass cannot decide are
      // shaded by the GPU in float on the first-root path and by the CPU in double on the
      // compositing path (which redoes such pixels whole); and the first-root path pins a
      // certain root within 5e-4 R, the compositing path within 1e-4 in w (~2.5e-4 R), so near
      // tangency their roots may differ by ~7.5e-4 R, and each takes ∂g/∂w from its own window
      // (root.frag's band window, nearest.frag's half of it). Near Barth's nodes, where the
      // normal turns fast, that moved the shade by up to 9/255 at 8 of its 9216 pixels (2 of
      // them repaired), Kummer's by 5/255 at 3 (none repaired) (measured 2026-12-25, once
      // nearest.frag searched the banded columns, lib/band_halves.glsl; 13 and 5 with the halves
      // alone; before, it repaired more pixels than differed): the bounds below, 20 pixels and
      // 9/255.
      long long differing = 0;
      double worst = 0.0;
      for (std::size_t i = 0; i < a.color.pixels.size(); i += 4) {
        double d = 0.0;
        for (std::size_t c = 0; c < 4; ++c)
          d = std::max(d, static_cast<double>(std::fabs(a.color.pixels[i + c] - b.color.pixels[i + c])));
        differing += d > 0.0;
        worst = std::max(worst, d);
      }
      if (differing > 0)
        std::printf("%s on the %s renderer: %lld pixels differ by up to %.4f (%lld repaired)\n", scene.name.c_str(),
                    name, differing, worst, b.stats.repaired);
      if (std::string(name) == "cpu" || usesDoubleOnGpu()) {
        EXPECT_EQ(differing, 0) << scene.name << " on the " << name << " renderer";
      } else {
        EXPECT_LE(differing, 20) << scene.name;
        EXPECT_LE(worst, 9.0 / 255.0 + 1e-6) << scene.name;
      }
    });
  }
}

TEST(Layers, TwoIdenticalTranslucentSurfacesBlendInClosedForm) {
  const auto sphere = compile("x^2+y^2+z^2-1");
  ClipVolume clip;
  clip.radius = 1.3;
  const Camera camera = defaultCamera(clip);
  const double a = 0.5, combined = 1.0 - (1.0 - a) * (1.0 - a); // half opacity each: 0.75 together
  const int size = 48;
  const RenderRequest two = layeredRequest({sphere.get(), sphere.get()}, a, camera, clip, size);
  const RenderRequest one = layeredRequest({sphere.get()}, combined, camera, clip, size);
  const FrustumMap map(camera, clip, 1.0);
  const CameraFrame frame{map.right(), map.up(), map.forward(), map.eye()};
  renderers().each([&](const char* name, const auto& render, double tolerance) {
    // Rounding only: CPU colours are doubles rounded to float once; GPU targets are 8-bit.
    const double colorTolerance = tolerance == kCpuTolerance ? 1e-6 : 1.0 / 255.0 + 1e-6;
    const RenderResult r2 = render(two), r1 = render(one);
    double worst = 0.0;
    for (std::size_t i = 0; i < r2.color.pixels.size(); ++i)
      worst = std::max(worst, static_cast<double>(std::fabs(r2.color.pixels[i] - r1.color.pixels[i])));
    EXPECT_LE(worst, colorTolerance) << name << ": two surfaces at a against one at 1 - (1 - a)^2";
    // Each pixel through the sphere: front and back crossings of both copies at the same w, so
    // C = combined c_front + (1 - combined) combined c_back + (1 - combined)^2 background, with
    // c = shadeHit at the crossing (∇f = 2 P).
    double worstBlend = 0.0;
    int pixels = 0;
    for (int q = 0; q < size; ++q)
      for (int p = 0; p < size; ++p) {
        const PixelRay ray = pixelRay(map, p, q, size);
        const glm::dvec3 e = ray.eye, d = ray.direction;
        const double b = ray.b;
        if (ray.closest * ray.closest > 0.9) continue; // near the silhouette or off the sphere
        const double h = std::sqrt(1.0 - ray.closest * ray.closest);
        const glm::dvec3 front = e + (-b - h) * d, back = e + (-b + h) * d;
        const glm::dvec3 cf = shadeHit(two.shading, frame, 2.0 * front, -d, front);
        const glm::dvec3 cb = shadeHit(two.shading, frame, 2.0 * back, -d, back);
        const glm::dvec3 bg(two.shading.background);
        const glm::dvec3 expected = combined * cf + (1.0 - combined) * combined * cb + std::pow(1.0 - combined, 2) * bg;
        for (int c = 0; c < 3; ++c) worstBlend = std::max(worstBlend, std::fabs(r2.color.at(p, q)[c] - expected[c]));
        ++pixels;
      }
    std::printf("%s: two spheres at %.2f = one at %.2f within %.1e; closed-form blend within %.1e on %d pixels\n", name,
                a, combined, worst, worstBlend, pixels);
    EXPECT_GT(pixels, 100);
    EXPECT_LE(worstBlend, shadedTolerance(tolerance)) << name;
  });
}

#ifdef SURFCAST_TEST_GPU
// Translucent gallery surfaces on the GPU: its certified compositing decides almost every ray
// itself, in double where fp64 is fast and in float without it (composite.frag's
// BANDED_LAYERS: each surface's banded columns and the band window's halves). From the column
// pass's T, float had left the CPU 7-41% of these rays at 256² (Barth 6.8%, Endraß 32.9%,
// Sarti 40.6%); from the banded columns 0.01-0.42%. Measured here at 128²; at most 2% each.
TEST(Layers, TranslucentGallerySurfacesAreDecidedOnTheGpu) {
  const int size = 128;
  int tested = 0;
  for (const Scene& scene : test::loadGallery()) {
    if (scene.name != "barth-sextic" && scene.name != "endrass-octic" && scene.name != "sarti-dodecic") continue;
    ++tested;
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    RenderRequest req = test::galleryRequest(scene, tape, bound.degree, size);
    req.surfaces.push_back(RenderSurface{&tape, 0, scene.shading.front, scene.shading.back, 0.5});
    renderers().context->makeCurrent();
    const RenderResult r = renderers().gpu.render(req);
    const double share = static_cast<double>(r.stats.repaired) / (size * size);
    std::printf("%s at opacity 0.5, %dx%d, in %s: %.3f%% of the rays to the CPU\n", scene.name.c_str(), size, size,
                r.stats.certifiedInDouble ? "double" : "float", 100.0 * share);
    EXPECT_TRUE(r.stats.certified);
    EXPECT_EQ(r.stats.undecided, 0) << scene.name;
    EXPECT_LE(share, 0.02) << scene.name;
  }
  EXPECT_EQ(tested, 3);
}

// Zoomed 10^6 onto Cayley's node at opacity 0.5: the GPU's picture is the CPU renderer's but for
// 8-bit rounding. Certified double's compositing pinned each crossing to 1e-4 of the depth and
// took its normal from the column pass's whole-depth coefficients: with fp64 30% of a 96²
// picture was up to 42/255 off, and said nothing. A deep view is certified in float
// (CertifiedFramePlan::prefersFloat), which marks what it cannot decide; the CPU redoes those.
TEST(Layers, DeepZoomTranslucentPictureIsTheCpuRenderers) {
  const auto cayley = compile("x^2+y^2+z^2+2*x*y*z-1");
  ClipVolume clip;
  clip.radius = 3.479;
  clip.halfExtent = glm::dvec3(3.479);
  Camera camera;
  camera.eye = {3.4, 3.8, 0.6};
  camera.target = {1.0, 1.0, -1.0};
  camera.fovYDegrees = 3e-5;
  const int size = 48;
  RenderRequest req = layeredRequest({cayley.get()}, 0.5, camera, clip, size);
  req.surfaceBuffers = false;
  req.rootLayers = false;
  const RenderResult cpu = renderers().cpu.render(req);
  renderers().context->makeCurrent();
  const RenderResult gpu = renderers().gpu.render(req);
  double worst = 0.0;
  long long differing = 0;
  for (std::size_t i = 0; i < cpu.color.pixels.size(); ++i) {
    const double d = std::fabs(cpu.color.pixels[i] - gpu.color.pixels[i]);
    worst = std::max(worst, d);
    differing += d > 1.0 / 255.0 + 1e-6;
  }
  std::printf("Cayley at 0.5 zoomed 10^6, %dx%d, in %s: %lld rays to the CPU, %lld channels beyond 1/255 (worst %.4f)\n",
              size, size, gpu.stats.certifiedInDouble ? "double" : "float", gpu.stats.repaired, differing, worst);
  EXPECT_EQ(differing, 0);
}

// Several opaque surfaces (nearest.frag, certified float from the banded columns' halves too):
// gallery surfaces with the unit sphere, both opaque. From the column pass's T float had left
// the CPU 4.3% of Barth's with the sphere at 512² (bench --compositing); measured here at 128²,
// at most 2% each.
TEST(Layers, SeveralOpaqueSurfacesAreDecidedOnTheGpu) {
  const int size = 128;
  const auto sphere = compile("x^2+y^2+z^2-1");
  int tested = 0;
  for (const Scene& scene : test::loadGallery()) {
    if (scene.name != "barth-sextic" && scene.name != "endrass-octic") continue;
    ++tested;
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    RenderRequest req = test::galleryRequest(scene, tape, bound.degree, size);
    req.surfaces.push_back(RenderSurface{&tape, 0, scene.shading.front, scene.shading.back, 1.0});
    req.surfaces.push_back(RenderSurface{&sphere->tape, 1, scene.shading.back, scene.shading.front, 1.0});
    renderers().context->makeCurrent();
    const RenderResult r = renderers().gpu.render(req);
    const double share = static_cast<double>(r.stats.repaired) / (size * size);
    std::printf("%s with the unit sphere, opaque, %dx%d, in %s: %.3f%% of the rays to the CPU\n", scene.name.c_str(),
                size, size, r.stats.certifiedInDouble ? "double" : "float", 100.0 * share);
    EXPECT_EQ(r.stats.undecided, 0) << scene.name;
    EXPECT_LE(share, 0.02) << scene.name;
  }
  EXPECT_EQ(tested, 2);
}
#endif

// Several opaque surfaces (on the GPU the nearest-root passes, nearest.frag): two overlapping
// spheres of different colours, opaque. Where a pixel's two front crossings are apart, it
// shows the nearer one, with its own material: the depth in closed form and the colour as
// shadeHit of that sphere's material at that point.
TEST(Layers, SeveralOpaqueSurfacesShowTheNearestInClosedForm) {
  const auto left = compile("(x+0.4)^2+y^2+z^2-0.49");
  const auto right = compile("(x-0.4)^2+y^2+z^2-0.49");
  ClipVolume clip;
  clip.radius = 1.3;
  Camera camera = defaultCamera(clip);
  camera.eye = {1.5, 0.8, 3.6}; // the right sphere partly in front of the left one
  const int size = 64;
  RenderRequest req = layeredRequest({left.get(), right.get()}, 1.0, camera, clip, size);
  req.rootLayers = false;
  Material blue = req.shading.front;
  blue.color = {0.2, 0.4, 0.9};
  req.surfaces[1].front = req.surfaces[1].back = blue;
  const FrustumMap map(camera, clip, 1.0);
  const CameraFrame frame{map.right(), map.up(), map.forward(), map.eye()};
  renderers().each([&](const char* name, const auto& render, double tolerance) {
    const RenderResult r = render(req);
    double worstDepth = 0.0, worstColor = 0.0;
    int pixels[2] = {0, 0};
    for (int q = 0; q < size; ++q)
      for (int p = 0; p < size; ++p) {
        const PixelRay ray = pixelRay(map, p, q, size);
        double hit[2] = {INFINITY, INFINITY};
        for (int s = 0; s < 2; ++s) {
          const glm::dvec3 e = ray.eye - glm::dvec3(s == 0 ? -0.4 : 0.4, 0.0, 0.0);
          const double b = glm::dot(e, ray.direction), c = glm::dot(e, e) - 0.49, disc = b * b - c;
          if (disc > 0.02) hit[s] = -b - std::sqrt(disc); // away from the silhouette
          else if (disc > -0.02) hit[0] = hit[1] = NAN;   // near it: ambiguous
        }
        if (std::isnan(hit[0]) || std::fabs(hit[0] - hit[1]) < 0.02 || std::isinf(std::min(hit[0], hit[1]))) continue;
        const int s = hit[1] < hit[0] ? 1 : 0;
        const glm::dvec3 at = ray.eye + hit[s] * ray.direction;
        const std::size_t i = static_cast<std::size_t>(q) * size + static_cast<std::size_t>(p);
        worstDepth = std::max(worstDepth, std::fabs(r.surface.depth[i] - hit[s]));
        ShadingModel model = req.shading;
        model.front = req.surfaces[static_cast<std::size_t>(s)].front;
        model.back = req.surfaces[static_cast<std::size_t>(s)].back;
        const glm::dvec3 expected =
            shadeHit(model, frame, 2.0 * (at - glm::dvec3(s == 0 ? -0.4 : 0.4, 0.0, 0.0)), -ray.direction, at);
        for (int c = 0; c < 3; ++c) worstColor = std::max(worstColor, std::fabs(r.color.at(p, q)[c] - expected[c]));
        ++pixels[s];
      }
    std::printf("%s: two opaque spheres, %d + %d pixels: depth within %.1e R, colour within %.1e\n", name, pixels[0],
                pixels[1], worstDepth / clip.radius, worstColor);
    EXPECT_GT(pixels[0], 200) << name;
    EXPECT_GT(pixels[1], 200) << name;
    EXPECT_LE(worstDepth, tolerance * clip.radius) << name;
    EXPECT_LE(worstColor, shadedTolerance(tolerance)) << name;
  });
}

#ifdef SURFCAST_TEST_GPU
// The GPU's compositing and nearest-root targets attach the shared targets' textures; those are
// rebuilt on a size change (the viewer's previews, the first-root path at another size). A
// scene drawn at size A, then another at size B, then the first at A again gives the first
// image again, on both the nearest-root (opaque) and the compositing (translucent) paths.
// (Checked by turning the rebuild off: the compositing path then fails here. The nearest-root
// path still draws the right image on llvmpipe, whose fresh depth texture reads 0, so its
// shading runs on every pixel; only slower.)
TEST(Layers, GpuTargetsFollowSizeChangesBetweenPaths) {
  const auto sphere = compile("x^2+y^2+z^2-1");
  const auto plane = compile("z-0.3*x");
  ClipVolume clip;
  clip.radius = 1.3;
  const Camera camera = defaultCamera(clip);
  for (const double opacity : {1.0, 0.5}) {
    RenderRequest two = layeredRequest({sphere.get(), plane.get()}, opacity, camera, clip, 40);
    two.surfaceBuffers = two.rootLayers = false;
    RenderRequest single = layeredRequest({sphere.get()}, 1.0, camera, clip, 24);
    single.surfaces.clear(); // the first-root path
    single.surfaceBuffers = single.rootLayers = false;
    renderers().context->makeCurrent();
    GpuRenderer& gpu = renderers().gpu;
    const Image before = gpu.render(two).color;
    gpu.render(single);
    const Image after = gpu.render(two).color;
    ASSERT_EQ(before.pixels.size(), after.pixels.size());
    int differing = 0;
    for (std::size_t i = 0; i < before.pixels.size(); ++i) differing += before.pixels[i] != after.pixels[i];
    EXPECT_EQ(differing, 0) << "opacity " << opacity;
  }
}
#endif

// Intersection lines: a torus and its bitangent plane. With lines, the pixels that change are
// darker (ink in front), a thin set (the two Villarceau circles, a pixel wide, and the two
// tangency points), and the two renderers draw the same ones.
TEST(Layers, IntersectionLinesAreThinDarkAndAgree) {
  const auto torus = compile("(x^2+y^2+z^2+0.81-0.1225)^2-4*0.81*(x^2+y^2)");
  const auto plane = compile("z-0.42211*x");
  ClipVolume clip;
  clip.radius = 1.31;
  Camera camera = defaultCamera(clip);
  camera.eye = {2.2, -5.0, 3.3};
  camera.up = {0.0, 0.0, 1.0};
  RenderRequest off = layeredRequest({torus.get(), plane.get()}, 0.6, camera, clip, 128);
  off.surfaceBuffers = false;
  off.rootLayers = false;
  RenderRequest on = off;
  on.intersectionLines = true;
  std::vector<Image> inked;
  renderers().each([&](const char* name, const auto& render, double) {
    const Image a = render(off).color, b = render(on).color;
    int changed = 0, lighter = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) {
        bool differs = false;
        for (int c = 0; c < 3; ++c) {
          differs = differs || a.at(x, y)[c] != b.at(x, y)[c];
          lighter += b.at(x, y)[c] > a.at(x, y)[c] + 1e-6f;
        }
        changed += differs;
      }
    std::printf("%s: intersection lines ink %d of %d pixels (%.2f%%), %d channels lighter\n", name, changed,
                a.width * a.height, 100.0 * changed / (a.width * a.height), lighter);
    EXPECT_GT(changed, 128) << name << ": two circles across a 128-pixel image";
    EXPECT_LT(changed, a.width * a.height / 20) << name << ": lines, not areas";
    EXPECT_EQ(lighter, 0) << name << ": ink only darkens";
    inked.push_back(b);
  });
  if (inked.size() == 2) {
    int apart = 0;
    for (std::size_t i = 0; i < inked[0].pixels.size(); ++i)
      apart += std::fabs(inked[0].pixels[i] - inked[1].pixels[i]) > 1.0f / 255.0f + 1e-6f;
    EXPECT_LE(apart, 16) << "GPU and CPU lines differ on more than a few channels";
  }
}

// Eight translucent degree-40 surfaces nested close together, x^40 + y^40 + z^40 + xyz = i/10
// (i = 1..8), as `surfcast render --formula ...` draws them (a typed formula's view, 96²): every pixel's
// crossings, their surfaces and depths, the same on the GPU as on the CPU, the certified oracle
// (both report 0 undecided). With one loop over the 40 steps of root_finder.glsl's
// firstPolygonZero, llvmpipe drew a lone crossing on the outermost surface on 5 pixels where
// there is none (a rolled loop, computed wrong in some lanes: bernstein.glsl, UNROLLED_END).
#ifdef SURFCAST_TEST_GPU
TEST(Layers, HighDegreeNestedSurfacesAgree) {
  std::vector<std::unique_ptr<Compiled>> compiled;
  std::vector<const Compiled*> surfaces;
  for (int i = 1; i <= 8; ++i) {
    compiled.push_back(compile("x^40+y^40+z^40+x*y*z-0." + std::to_string(i)));
    surfaces.push_back(compiled.back().get());
  }
  ClipVolume clip; // a typed --formula's (app/scene_options.cpp)
  clip.radius = 2.0;
  clip.halfExtent = glm::dvec3(2.0);
  const int size = 96;
  const RenderRequest req = layeredRequest(surfaces, 0.4, defaultCamera(clip), clip, size);
  ASSERT_EQ(req.degree, 40);
  std::vector<RenderResult> results;
  renderers().each([&](const char* name, const auto& render, double) {
    results.push_back(render(req));
    EXPECT_EQ(results.back().stats.undecided, 0) << name;
  });
  ASSERT_EQ(results.size(), 2u);
  const SurfaceBuffers &cpu = results[0].surface, &gpu = results[1].surface;
  const std::size_t layers = static_cast<std::size_t>(req.layers);
  int hit = 0, differing = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(size) * size; ++i) {
    hit += !std::isnan(cpu.layerDepth[i * layers]);
    std::vector<Crossing> expected;
    for (std::size_t k = 0; k < layers && !std::isnan(cpu.layerDepth[i * layers + k]); ++k)
      expected.push_back({cpu.layerDepth[i * layers + k], static_cast<int>(cpu.layerSurface[i * layers + k])});
    const double err = crossingError(gpu, i, expected);
    differing += !(err <= kGpuTolerance * clip.radius);
    if (std::isfinite(err)) worst = std::max(worst, err);
  }
  std::printf("eight nested degree-40 surfaces: %d hit pixels, %d differ, largest depth difference %.2e\n", hit,
              differing, worst);
  EXPECT_GT(hit, size * size / 4);
  EXPECT_EQ(differing, 0);
}
#endif

// The first `limit` exact crossings of every pixel, on the renderers' rays, as depths.
struct OracleImage {
  std::vector<test::ExactCrossings> crossings;
};

OracleImage oracleImage(const test::ExactOracle& oracle, std::size_t limit) { return {oracle.traceAllImage(limit)}; }

TEST(Layers, AllCrossingsAgreeWithTheExactOracleOnTheGallery) {
  const std::vector<std::string> names{"sphere",     "cayley-cubic",      "clebsch-cubic", "kummer-quartic",
                                       "torus",      "togliatti-quintic", "barth-sextic",  "heart",
                                       "tanglecube", "chmutov-octic"};
  const int size = 128;
  int tested = 0;
  std::printf("%-18s %6s %8s %10s %10s\n", "surface", "clear", "crossings", "cpu wrong", "gpu wrong");
  for (const Scene& scene : test::loadGallery()) {
    if (std::find(names.begin(), names.end(), scene.name) == names.end()) continue;
    ++tested;
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    RenderRequest req = test::galleryRequest(scene, tape, bound.degree, size);
    req.rootLayers = true;
    req.surfaces.push_back(RenderSurface{&tape, 0, scene.shading.front, scene.shading.back, 1.0});
    const FrustumMap map(req.camera, req.clip, 1.0);
    const test::ExactOracle oracle(bound.folded, map, size, size);
    const OracleImage truth = oracleImage(oracle, static_cast<std::size_t>(req.layers));
    std::printf("%-18s", scene.name.c_str());
    bool first = true;
    renderers().each([&](const char* name, const auto& render, double) {
      const RenderResult r = render(req);
      int clear = 0, wrong = 0;
      long long crossings = 0;
      for (int q = 0; q < size; ++q)
        for (int p = 0; p < size; ++p) {
          const std::size_t i = static_cast<std::size_t>(q) * size + p;
          const test::ExactCrossings& t = truth.crossings[i];
          if (t.ambiguous) continue;
          ++clear;
          crossings += static_cast<long long>(t.w.size());
          std::vector<Crossing> expected;
          for (double w : t.w) {
            const glm::dvec3 at = map.worldFromFrustum((p + 0.5) / size, (q + 0.5) / size, w);
            const double depth =
                map.perspective() ? glm::length(at - map.eye()) : glm::dot(at - map.eye(), map.forward());
            expected.push_back({depth, 0});
          }
          wrong += !(crossingError(r.surface, i, expected) <= kGpuTolerance * scene.clip.boundingRadius());
        }
      if (first) std::printf(" %6d %8lld", clear, crossings);
      first = false;
      const double fraction = clear ? static_cast<double>(wrong) / clear : 0.0;
      std::printf(" %9.3f%%", 100.0 * fraction);
      EXPECT_EQ(wrong, 0) << scene.name << " on the " << name << " renderer: " << 100.0 * fraction << "% wrong";
      EXPECT_GT(clear, size * size / 2) << scene.name;
    });
    std::printf("\n");
  }
  EXPECT_EQ(tested, static_cast<int>(names.size())) << "a listed gallery surface is missing";
}

TEST(ExactOracle, FindsEveryRootOfProducts) {
  // Degree 40: i / 64 for i = 1..40; in [0.1, 0.5]: 7/64 .. 32/64, the first 8 of them.
  std::vector<std::pair<long, long>> roots;
  for (long i = 1; i <= 40; ++i) roots.push_back({i, 64});
  test::ExactCrossings c = test::ExactOracle::allRootsOfProduct(roots, 0.1, 0.5, 8);
  EXPECT_FALSE(c.ambiguous);
  ASSERT_EQ(c.w.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_NEAR(c.w[k], (7.0 + static_cast<double>(k)) / 64.0, 1e-11);
  // A double root: one entry, ambiguous.
  c = test::ExactOracle::allRootsOfProduct({{1, 4}, {1, 2}, {1, 2}, {3, 4}}, 0.0, 1.0, 8);
  EXPECT_TRUE(c.ambiguous);
  ASSERT_EQ(c.w.size(), 3u);
  EXPECT_NEAR(c.w[1], 0.5, 1e-11);
  // Two roots 2^-12 apart (below kCrossingSeparation): found, but ambiguous to count.
  c = test::ExactOracle::allRootsOfProduct({{1024, 4096}, {1025, 4096}}, 0.0, 1.0, 8);
  EXPECT_EQ(c.w.size(), 2u);
  EXPECT_TRUE(c.ambiguous);
  c = test::ExactOracle::allRootsOfProduct({{1, 3}, {2, 3}}, 0.4, 0.6, 8);
  EXPECT_TRUE(c.w.empty() && !c.ambiguous);
}

} // namespace
} // namespace sc
