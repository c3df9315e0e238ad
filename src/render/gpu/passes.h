// The GPU renderer's passes as a table: for each pass, its shader files (vertex, then the
// fragment stage's library files and main file, in order) and the defines its programs are
// compiled with. GpuRenderer builds its programs from it, and the shader tests build the same
// programs from it, so the two cannot drift apart.
#pragma once

#include "gl/program.h"

#include <vector>

namespace sc::gpu {

// The root finder's settings in root.frag (and probe.frag, which the tests run it through):
// w to 1e-6 (world error ~1e-6 of the depth range), 64 subdivision steps. Coefficients are
// compared with exact zero only: in float the ray coefficients of a high-degree surface carry
// noise of ~1e-6 of max|c|, and a zero band of that width turns every region where f merely
// comes close to 0 into a hit, while exact signs keep the plain path's hit/miss agreement with
// the CPU renderer (tests/gpu_agreement_test.cpp).
inline constexpr float kRootTolerance = 1e-6f;
inline constexpr int kRootMaxSteps = 64;
// A root the CPU repaired is written as kRepairedOffset + w with the CPU's ∂g/∂u beside it
// (GpuRenderer::repair); shade.frag tells it by x >= REPAIRED_OFFSET (w <= 1 otherwise).
inline constexpr double kRepairedOffset = 2.0;
// root.frag, a deep band's window (core/column_bands.h): an isolated root is pinned to this share
// of its window where that is more than δ (a quarter pixel). Float resolves a root's position to
// ~1e-7 of its window (Cayley's cubic at ~1e6 zoom: a far sheet's root in a window of 4 R, where
// a pixel is 7e-9 of it, was isolated at once and then left uncertain by the pin at w ± δ); 1e-5
// leaves r's float noise a hundredfold margin.
inline constexpr double kIsolatedShare = 1e-5;
// Certified float from this degree: every certain root's normal from the formula's gradient on
// the CPU (root.frag's NORMALS_FROM_FORMULA; GpuRenderer::repair). Why: shade.frag's ∂g/∂u in
// float from the column's T' carries float's rounding of the frustum's far values, which grows
// with the degree, and no bound of it decided enough normals to pay; below 28 its angle stays
// within the gallery's float tolerance (tests/normal_test.cpp; the figures in docs/benchmarks.md,
// "High degrees in triple-double, and their normals from the formula").
inline constexpr int kFormulaNormalsFrom = 28;

enum class Pass {
  Column,    // column.frag: T_pjk = Σ_i M_pi g_ijk (and T') per image column
  Root,      // root.frag over the clip outline: c_k per pixel, the first root, certified or not
  Marks,     // marks.frag: whether root.frag marked any ray uncertain (an occlusion query)
  Shade,     // shade.frag: the normal and the shaded color where there is a root
  Probe,     // probe.frag, for the tests only: the root finder on rows of coefficients
  CertifiedProbe, // certified_probe.frag, for the tests only: the certified finder on rows
  Composite, // composite.frag over the clip outline: all crossings of several surfaces, blended
  Nearest,   // nearest.frag, once per surface: the nearest root of several opaque surfaces
  // root.frag with CONTRACTION_ONLY 1: up to its first contraction, no finder (surfcast bench
  // --passes: the root pass's time split into contraction and root finding)
  Contraction,
};

struct PassFiles {
  const char* vertex;
  std::vector<const char*> fragment; // library files first, the pass's own file last
};

const PassFiles& passFiles(Pass pass);

// What a program of a pass is compiled for (the defines of shaders/README.md).
struct ProgramConfig {
  int degree = 0;
  int coefficients = 0; // MAX_COEFFS: array length, whole texels of coefficients
  int texelsPerRow = 0; // KP = ceil((d+1) / PACK)
  int blockTexels = 0;  // G_TEXELS: vec4s of the G uniform block
  bool surfaceBuffers = false;
  bool inDouble = false; // REAL_IS_DOUBLE
  bool certified = false;
  bool localBounds = false; // LOCAL_BOUNDS (certified: a bound per coefficient; CertifiedFramePlan::localBounds)
  bool halvesFirst = false; // HALVES_FIRST (certified float: the band windows' halves without the whole)
  bool deepBands = false;   // DEEP_BANDS (certified float: the frame may have deep bands, core/column_bands.h;
                            // BAND_WINDOWS kDeepBandWindows, else kBandWindows)
  bool normalsFromFormula = false; // NORMALS_FROM_FORMULA (certified float: every root's normal from the CPU)
  bool gInBlock = false;    // G_IN_BLOCK
  int surfaces = 1;         // SURFACES (composite.frag)
  bool bandedLayers = false; // BANDED_LAYERS (composite.frag, nearest.frag in certified float: each
                             // surface's banded columns, lib/band_halves.glsl)
  bool rootLayers = false;  // ROOT_LAYERS (composite.frag: the crossings for --aov roots, not colour)
  bool nearest = false;     // NEAREST (shade.frag: the surface and material of nearest.frag's root)
  bool contractionOnly = false; // CONTRACTION_ONLY (root.frag; buildPass sets it for Pass::Contraction)
};

gl::Defines passDefines(const ProgramConfig& config);

// The program of pass for config (GLSL 400 core in double, 330 core in float). Throws
// gl::ShaderError with file:line on a compile or link error.
gl::Program buildPass(Pass pass, const ProgramConfig& config);

} // namespace sc::gpu
