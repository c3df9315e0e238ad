// Zoomed in onto singular points, 10^2 to 10^8, both renderers against the certified oracle
// (support/exact_oracle.h with the rays' exact ends: a pixel is 1e-10 wide at 10^8). What a
// user does: nodes and a cusp of several surfaces, perspective and orthographic, the point at
// the image's centre, off it, and panned to the image's edge. ctest runs it as is and with fp64
// hidden (MESA_EXTENSION_OVERRIDE), so both certified programs of the GPU renderer are covered.
//
// Criterion: no wrong pixel among the unambiguous ones (hit or miss as the oracle says, and a
// hit within 1e-3 R of the oracle's, R the clip radius: the suite's tolerance, which the
// certified finders pin a root to). A picture that cannot be certified must say so: a ray left
// undecided is counted, never drawn as certain. It reproduces the deep-zoom miss of 2026-12-22:
// the clip outline's vertices 10^6 image widths out, which llvmpipe's rasterizer could not take,
// left 15% of Cayley's cubic uncovered (core/clip_outline.h).
#include "core/double_double.h"
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "core/frustum.h"
#include "core/scene.h"
#include "render/cpu/cpu_renderer.h"
#include "support/exact_oracle.h"
#include "support/oracle_pixels.h"
#ifdef SURFCAST_TEST_GPU
#include "gl/gl_api.h"
#include "platform/context.h"
#include "render/gpu/gpu_renderer.h"
#endif

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace sc {
namespace {

constexpr int kSize = 40;
// A hit's position: within 1e-3 R (R the clip radius, as tests/degree_oracle_test.cpp) and, zoomed
// in, within half a pixel (δ is a fraction of one: FrustumMap::pixelCapped). The GPU's roots
// come back as floats of w in [2, 3] (kRepairedOffset + w, an ulp 2^-22 of the depth range):
// its positions, not its pictures, are held to two of those.
constexpr double kPositionTolerance = 1e-3;
double positionTolerance(const FrustumMap& map, double radius, bool floatW) {
  const double depth = map.farDistance() - map.nearDistance();
  return std::min(kPositionTolerance * radius, std::max(0.5 * map.pixelHeight(kSize), floatW ? 0x1p-21 * depth : 0.0));
}
// The normal against ∇f at the exact hit (double-double through the tape; the hit is within
// ~1e-15 of the ray's true root, the singular point at least a pixel, 1e-10, away): what the
// user sees of a hit. 0.05 rad as tests/degree_oracle_test.cpp allows between the renderers.
constexpr double kNormalAngle = 0.05;

struct Singularity {
  std::string name, formula;
  glm::dvec3 point, eye;
  double clipRadius;
};

// Nodes (A1: Cayley's cubic, a quartic cone, a sextic) and a cusp (A2: x^2 + y^2 = z^3, seen
// from above its horn, whose width shrinks like z^(3/2): from the side it leaves a zoomed view
// empty), each from an eye not on an axis.
std::vector<Singularity> singularities() {
  return {
      {"cayley-node", "x^2+y^2+z^2+2*x*y*z-1", {1.0, 1.0, -1.0}, {3.4, 3.8, 0.6}, 3.479},
      {"quartic-node", "(x^2+y^2+z^2)^2-(x^2+0.5*y^2-z^2)", {0.0, 0.0, 0.0}, {1.9, 1.3, 2.6}, 1.4},
      {"cusp", "x^2+y^2-z^3", {0.0, 0.0, 0.0}, {0.5, -0.3, 2.2}, 1.2}, // from above the horn
      {"sextic-node", "(x^2+y^2+z^2)^3-(x^2-0.7*y^2+0.4*z^2-0.3*x*z)", {0.0, 0.0, 0.0}, {-1.6, 1.2, 2.3}, 1.3},
  };
}

enum class Placement { Centre, Off, Edge };

// The camera looking at the singular point zoomed by `zoom` against a 30° view (orthographic:
// the same height at the point), the point at the centre, a third of the way to the corner, or
// on the image's left edge.
Camera zoomedCamera(const Singularity& s, Projection projection, double zoom, Placement placement) {
  Camera c;
  c.projection = projection;
  c.eye = s.eye;
  const double distance = glm::length(s.point - s.eye);
  const double halfHeight = std::tan(15.0 * 3.14159265358979323846 / 180.0) * distance / zoom;
  c.fovYDegrees = 30.0 / zoom;
  c.orthoHeight = 2.0 * halfHeight;
  const glm::dvec3 forward = glm::normalize(s.point - s.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, c.up));
  const glm::dvec3 up = glm::cross(right, forward);
  glm::dvec3 shift(0.0);
  if (placement == Placement::Off) shift = (right * 0.35 + up * 0.3) * halfHeight;
  if (placement == Placement::Edge) shift = right * halfHeight; // the point on the left edge
  c.target = s.point + shift;
  if (projection == Projection::Orthographic) c.eye = s.eye + shift; // pan, not turn
  return c;
}

struct Score {
  int unambiguous = 0, hits = 0, missed = 0, extra = 0, misplaced = 0, turned = 0;
  double worstPosition = 0.0; // of the clip radius
  double worstAngle = 0.0;    // of the normal against ∇f at the exact hit, in radians
  int wrongHits() const { return missed + extra + misplaced; }
};

// ∇f at p, unit length (zero where it vanishes).
glm::dvec3 unitGradient(const expr::Tape& tape, const glm::dvec3& p) {
  const DoubleDouble point[3] = {p.x, p.y, p.z};
  DoubleDouble value, gradient[3];
  tape.evaluateWithGradient(point, value, gradient);
  const glm::dvec3 g(gradient[0].hi, gradient[1].hi, gradient[2].hi);
  const double length = glm::length(g);
  return length > 0.0 ? g / length : g;
}

Score score(const SurfaceBuffers& s, const std::vector<test::ExactHit>& truth, const FrustumMap& map, double radius,
            double tolerance, const expr::Tape& tape) {
  Score sc;
  test::forEachUnambiguous(s, truth, map, kSize, kSize, [&](const test::OraclePixel& px) {
    ++sc.unambiguous;
    sc.hits += px.truth;
    if (px.hit != px.truth) {
      (px.truth ? sc.missed : sc.extra) += 1;
      return;
    }
    if (!px.hit) return;
    const double off = glm::length(px.got - px.exact) / radius;
    sc.worstPosition = std::max(sc.worstPosition, off);
    sc.misplaced += off * radius > tolerance;
    const glm::dvec3 normal(s.normal[3 * px.i], s.normal[3 * px.i + 1], s.normal[3 * px.i + 2]);
    const double angle = std::acos(std::min(1.0, std::fabs(glm::dot(normal, unitGradient(tape, px.exact)))));
    sc.worstAngle = std::max(sc.worstAngle, angle);
    sc.turned += angle > kNormalAngle;
  });
  return sc;
}

struct Setting {
  Projection projection;
  double zoom;
  Placement placement;
};

// Every zoom in both projections; the placements taken in turn, so that each surface meets
// each placement at several zooms (the full product would triple the oracle's time).
std::vector<Setting> settings(int surfaceIndex) {
  std::vector<Setting> out;
  const Placement placements[] = {Placement::Centre, Placement::Off, Placement::Edge};
  int k = surfaceIndex;
  for (double zoom : {1e2, 1e4, 1e6, 1e8})
    for (Projection projection : {Projection::Perspective, Projection::Orthographic})
      out.push_back({projection, zoom, placements[k++ % 3]});
  return out;
}

const char* placementName(Placement p) {
  return p == Placement::Centre ? "centre" : p == Placement::Off ? "off" : "edge";
}

TEST(DeepZoom, ExactAtEveryZoomBothRenderers) {
#ifdef SURFCAST_TEST_GPU
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the GPU tests must run";
  GpuRenderer gpu;
  // Auto: certified double where fp64 is fast, but these views are zoomed in: certified float
  // with the deep bands (CertifiedFramePlan::prefersFloat).
  std::printf("GL: %s; fp64 %s; the GPU certifies these views in float\n", platform::rendererString().c_str(),
              gpu.usesDouble(3) ? "fast" : "not offered");
#endif
  CpuRenderer cpu;
  std::printf("%-13s %-5s %6s %-6s %5s %5s | %-32s | %-32s %7s %7s\n", "case", "proj", "zoom", "where", "clear",
              "hits", "cpu miss/extra/off/turned (worst)", "gpu miss/extra/off/turned (worst)", "gpu rep", "undec");
  const std::vector<Singularity> all = singularities();
  for (std::size_t si = 0; si < all.size(); ++si) {
    const Singularity& s = all[si];
    const expr::BoundFormula bound = expr::compileFormula(s.formula, {});
    const expr::Tape tape(bound.folded);
    for (const Setting& set : settings(static_cast<int>(si))) {
      RenderRequest req;
      req.formula = &tape;
      req.degree = bound.degree;
      req.clip.radius = s.clipRadius;
      req.camera = zoomedCamera(s, set.projection, set.zoom, set.placement);
      req.width = req.height = kSize;
      req.surfaceBuffers = true;
      const FrustumMap map(req.camera, req.clip, 1.0);
      const test::ExactOracle oracle(bound.folded, map, kSize, kSize, test::RayEnds::Exact);
      const std::vector<test::ExactHit> truth = oracle.traceImage();
      const std::string what = s.name + (set.projection == Projection::Perspective ? " perspective" : " orthographic") +
                               " zoom " + std::to_string(set.zoom) + " " + placementName(set.placement);
      const RenderResult c = cpu.render(req);
      const Score onCpu = score(c.surface, truth, map, s.clipRadius, positionTolerance(map, s.clipRadius, false), tape);
      EXPECT_GT(onCpu.unambiguous, kSize * kSize / 2) << what;
      EXPECT_GT(onCpu.hits, 0) << what;
      EXPECT_EQ(onCpu.wrongHits(), 0) << what << ": CPU renderer";
      EXPECT_EQ(onCpu.turned, 0) << what << ": CPU renderer's normals";
      EXPECT_EQ(c.stats.undecided, 0) << what << ": CPU renderer";
      std::printf("%-13s %-5s %6.0e %-6s %5d %5d | %4d %4d %4d %4d %7.1e %6.3f |", s.name.c_str(),
                  set.projection == Projection::Perspective ? "persp" : "ortho", set.zoom,
                  placementName(set.placement), onCpu.unambiguous, onCpu.hits, onCpu.missed, onCpu.extra,
                  onCpu.misplaced, onCpu.turned, onCpu.worstPosition, onCpu.worstAngle);
#ifdef SURFCAST_TEST_GPU
      const RenderResult g = gpu.render(req);
      const Score onGpu = score(g.surface, truth, map, s.clipRadius, positionTolerance(map, s.clipRadius, true), tape);
      EXPECT_EQ(onGpu.wrongHits(), 0) << what << ": GPU renderer";
      // Normals: certified in double, and in certified float in a deep band's windows (from
      // their own T'; every band of these views is deep): root.frag marks a root whose normal is
      // not certain, and the CPU brings it from the formula.
      EXPECT_EQ(onGpu.turned, 0) << what << ": GPU renderer's normals";
      EXPECT_EQ(g.stats.undecided, 0) << what << ": GPU renderer";
      std::printf(" %4d %4d %4d %4d %7.1e %6.3f %6.2f%% %7lld", onGpu.missed, onGpu.extra, onGpu.misplaced,
                  onGpu.turned, onGpu.worstPosition, onGpu.worstAngle, 100.0 * g.stats.repairedFraction(),
                  g.stats.undecided);
#endif
      std::printf("\n");
      std::fflush(stdout);
    }
  }
}

} // namespace
} // namespace sc
