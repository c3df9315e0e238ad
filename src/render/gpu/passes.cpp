#include "render/gpu/passes.h"

#include "core/clip_outline.h"
#include "core/column_bands.h"
#include "core/normal_bound.h"
#include "core/shading.h"
#include "render/render_types.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace sc::gpu {
namespace {

// Vertices of the clip outline (core/clip_outline.h): a sphere's polygon or a box's hull (<= 8),
// each cut by the image's four sides (one more vertex per side at most: the polygon is convex).
constexpr int kMaxOutline = std::max(kClipOutlineSides, 8) + 4;

// A double as a GLSL float literal, with all the digits a float holds.
std::string floatLiteral(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

} // namespace

const PassFiles& passFiles(Pass pass) {
  static const PassFiles column{"fullscreen.vert", {"lib/precision.glsl", "column.frag"}};
  static const PassFiles root{"outline.vert",
                              {"lib/precision.glsl", "lib/bernstein.glsl", "lib/root_finder.glsl",
                               "lib/certified_root.glsl", "lib/frustum.glsl", "lib/contract.glsl",
                               "lib/normal_bound.glsl", "root.frag"}};
  static const PassFiles nearest{"outline.vert",
                                 {"lib/precision.glsl", "lib/bernstein.glsl", "lib/root_finder.glsl",
                                  "lib/certified_root.glsl", "lib/frustum.glsl", "lib/contract.glsl",
                                  "lib/band_halves.glsl", "nearest.frag"}};
  static const PassFiles marks{"fullscreen.vert", {"lib/precision.glsl", "marks.frag"}};
  static const PassFiles shade{"fullscreen.vert",
                               {"lib/precision.glsl", "lib/bernstein.glsl", "lib/frustum.glsl", "lib/shading.glsl",
                                "lib/contract.glsl", "shade.frag"}};
  static const PassFiles probe{"fullscreen.vert",
                               {"lib/precision.glsl", "lib/bernstein.glsl", "lib/root_finder.glsl", "probe.frag"}};
  static const PassFiles certifiedProbe{"fullscreen.vert",
                                        {"lib/precision.glsl", "lib/bernstein.glsl", "lib/root_finder.glsl",
                                         "lib/certified_root.glsl", "certified_probe.frag"}};
  static const PassFiles composite{"outline.vert",
                                   {"lib/precision.glsl", "lib/bernstein.glsl", "lib/root_finder.glsl",
                                    "lib/certified_root.glsl", "lib/frustum.glsl", "lib/shading.glsl",
                                    "lib/contract.glsl", "lib/band_halves.glsl", "composite.frag"}};
  switch (pass) {
  case Pass::Composite: return composite;
  case Pass::Nearest: return nearest;
  case Pass::Probe: return probe;
  case Pass::CertifiedProbe: return certifiedProbe;
  case Pass::Column: return column;
  case Pass::Root:
  case Pass::Contraction: return root;
  case Pass::Marks: return marks;
  case Pass::Shade: break;
  }
  return shade;
}

gl::Defines passDefines(const ProgramConfig& c) {
  return {{"MAX_DEGREE", std::to_string(c.degree)},
          {"MAX_COEFFS", std::to_string(c.coefficients)},
          {"KP", std::to_string(c.texelsPerRow)},
          {"SURFACE_BUFFERS", c.surfaceBuffers ? "1" : "0"},
          {"REAL_IS_DOUBLE", c.inDouble ? "1" : "0"},
          {"CERTIFIED", c.certified ? "1" : "0"},
          {"LOCAL_BOUNDS", c.localBounds ? "1" : "0"},
          {"HALVES_FIRST", c.halvesFirst ? "1" : "0"},
          {"DEEP_BANDS", c.deepBands ? "1" : "0"},
          {"NORMALS_FROM_FORMULA", c.normalsFromFormula ? "1" : "0"},
          {"G_IN_BLOCK", c.gInBlock ? "1" : "0"},
          {"G_TEXELS", std::to_string(c.blockTexels)},
          {"MAX_OUTLINE", std::to_string(kMaxOutline)},
          // sin(kCertainNormalAngle) for lib/normal_bound.glsl, rounded down (a bound's side).
          {"CERTAIN_NORMAL_SINE", floatLiteral(std::sin(kCertainNormalAngle) * (1.0 - 1e-6))},
          {"MAX_LIGHTS", std::to_string(kMaxLights)},
          {"BAND_WINDOWS", std::to_string(c.deepBands ? kDeepBandWindows : kBandWindows)},
          {"REPAIRED_OFFSET", std::to_string(kRepairedOffset)},
          {"ISOLATED_SHARE", floatLiteral(kIsolatedShare)},
          {"SURFACES", std::to_string(c.surfaces)},
          {"BANDED_LAYERS", c.bandedLayers ? "1" : "0"},
          {"ROOT_LAYERS", c.rootLayers ? "1" : "0"},
          {"NEAREST", c.nearest ? "1" : "0"},
          {"CONTRACTION_ONLY", c.contractionOnly ? "1" : "0"},
          {"MAX_LAYERS", std::to_string(kMaxLayers)},
          {"OPAQUE_ENOUGH", std::to_string(kOpaqueEnough)},
          {"CROSSING_TIE", std::to_string(kCrossingTie)},
          {"LINE_INK", std::to_string(kLineInk)},
          {"LINE_PIXELS", std::to_string(kLinePixels)}};
}

gl::Program buildPass(Pass pass, const ProgramConfig& config) {
  const PassFiles& files = passFiles(pass);
  std::vector<std::string> fragment(files.fragment.begin(), files.fragment.end());
  ProgramConfig c = config;
  c.contractionOnly = pass == Pass::Contraction;
  return gl::Program::build({{GL_VERTEX_SHADER, {files.vertex}}, {GL_FRAGMENT_SHADER, fragment}}, passDefines(c),
                            c.inDouble ? gl::kGlslVersionDouble : gl::kGlslVersion);
}

} // namespace sc::gpu
