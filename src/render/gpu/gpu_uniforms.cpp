// The GPU renderer's uniforms: the frustum, the clip volume, the root finder's settings,
// materials and lights (shared by root.frag and shade.frag), and the certified bound's terms.
#include "render/gpu/gpu_renderer.h"

#include "render/gpu/gpu_detail.h"
#include "render/gpu/passes.h"

#include <glm/geometric.hpp>

#include <algorithm>

namespace sc {
namespace {

// The certified passes' δ: a certain root lies within δ of the true first root. composite.frag
// and nearest.frag: 1e-4 in w (~2-3e-4 R for a clip sphere of radius R, 1e-4 of the depth range
// a ray spans). root.frag: 5e-4 R in world units, half the 1e-3 R the agreement tests allow (the
// ray's δ in w is that over its length, ~2.5e-4 on the central ray); pinning the root within
// 2.5x the width let float certify more of the rays near tangency, where r(w ± δ) is small.
// Zoomed in, both are capped to a fraction of a pixel (FrustumMap::pixelCapped): δ at a quarter,
// the finder's tolerance at a thousandth.
constexpr float kPositionWidth = 1e-4f;
constexpr double kPositionWorld = 5e-4;
constexpr double kPositionPixels = 0.25, kTolerancePixels = 1e-3;

void setVec3(gl::Program& p, const char* name, const glm::dvec3& v) {
  gl::gl.Uniform3f(p.uniform(name), static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
}

void setMaterial(gl::Program& p, const std::string& prefix, const Material& m) {
  setVec3(p, (prefix + ".color").c_str(), m.color);
  gl::gl.Uniform1f(p.uniform((prefix + ".ambient").c_str()), static_cast<float>(m.ambient));
  gl::gl.Uniform1f(p.uniform((prefix + ".diffuse").c_str()), static_cast<float>(m.diffuse));
  gl::gl.Uniform1f(p.uniform((prefix + ".specular").c_str()), static_cast<float>(m.specular));
  gl::gl.Uniform1f(p.uniform((prefix + ".shininess").c_str()), static_cast<float>(m.shininess));
}

} // namespace

void GpuRenderer::setSurfaceUniforms(gl::Program& p, const RenderRequest& req, const FrustumMap& map, int width,
                                     int height) {
  setVec3(p, "uEye", map.eye());
  setVec3(p, "uRight", map.right());
  setVec3(p, "uUp", map.up());
  setVec3(p, "uForward", map.forward());
  gl::gl.Uniform2f(p.uniform("uNearFar"), static_cast<float>(map.nearDistance()),
                   static_cast<float>(map.farDistance()));
  gl::gl.Uniform2f(p.uniform("uNearHalf"), static_cast<float>(map.nearHalfWidth()),
                   static_cast<float>(map.nearHalfHeight()));
  gl::gl.Uniform2f(p.uniform("uFarHalf"), static_cast<float>(map.farHalfWidth()),
                   static_cast<float>(map.farHalfHeight()));
  gl::gl.Uniform1i(p.uniform("uPerspective"), map.perspective() ? 1 : 0);
  const ClipVolume& clip = map.clip();
  gl::gl.Uniform1i(p.uniform("uClipShape"), clip.shape == ClipShape::Sphere ? 0 : clip.shape == ClipShape::Box ? 1 : 2);
  setVec3(p, "uClipCenter", clip.center);
  gl::gl.Uniform1f(p.uniform("uClipRadius"), static_cast<float>(clip.radius));
  setVec3(p, "uClipHalfExtent", clip.halfExtent);
  gl::gl.Uniform2i(p.uniform("uImageSize"), width, height);
  const double depth = map.farDistance() - map.nearDistance(); // w's length in the world, on the axis
  const double tolerance = map.pixelCapped(gpu::kRootTolerance * depth, height, kTolerancePixels) / depth;
  gl::gl.Uniform1f(p.uniform("uTolerance"), static_cast<float>(tolerance));
  gl::gl.Uniform1f(p.uniform("uZeroRelative"), 0.0f);
  gl::gl.Uniform1i(p.uniform("uMaxSteps"), gpu::kRootMaxSteps);
  setMaterial(p, "uFront", req.shading.front);
  setMaterial(p, "uBack", req.shading.back);
  const int lights = std::min<int>(kMaxLights, static_cast<int>(req.shading.lights.size()));
  gl::gl.Uniform1i(p.uniform("uLightCount"), lights);
  const CameraFrame frame{map.right(), map.up(), map.forward(), map.eye()};
  std::vector<float> dirs, colors, points;
  for (int i = 0; i < lights; ++i) {
    const Light& l = req.shading.lights[static_cast<std::size_t>(i)];
    const glm::dvec3 w = worldLightDirection(l, frame), at = worldPoint(l.position, frame);
    for (int a = 0; a < 3; ++a) {
      dirs.push_back(static_cast<float>(w[a]));
      colors.push_back(static_cast<float>(l.color[a]));
      points.push_back(static_cast<float>(at[a]));
    }
    points.push_back(l.point ? 1.0f : 0.0f);
  }
  if (lights > 0) {
    gl::gl.Uniform3fv(p.uniform("uLightDirection[0]"), lights, dirs.data());
    gl::gl.Uniform3fv(p.uniform("uLightColor[0]"), lights, colors.data());
    gl::gl.Uniform4fv(p.uniform("uLightPoint[0]"), lights, points.data());
  }
  const glm::dvec3 h = worldPoint(req.shading.highlightPoint, frame);
  gl::gl.Uniform4f(p.uniform("uHighlightPoint"), static_cast<float>(h.x), static_cast<float>(h.y),
                   static_cast<float>(h.z), req.shading.highlightsFromPoint ? 1.0f : 0.0f);
  gl::gl.Uniform2f(p.uniform("uDepthCue"), static_cast<float>(req.shading.cueNear),
                   static_cast<float>(req.shading.cueFar));
}

double GpuRenderer::positionWorld(const FrustumMap& map, int height) {
  return map.pixelCapped(kPositionWorld * map.clip().boundingRadius(), height, kPositionPixels);
}

// root.frag's certified bounds: B (uploadCertifiedStart) or, in float, the banded columns' scales,
// windows and local basis (uploadColumnBands); the units its contraction is scaled by and the
// width a certain root is pinned to.
void GpuRenderer::setCertifiedUniforms(gl::Program& root, const FrustumMap& map, int degree, int height) {
  gpu::bindTexture(2, m_bound, root.uniform("uBound"));
  gpu::bindTexture(6, m_clip, root.uniform("uClip"));
  const bool banded = columnsOnCpu(degree);
  setBoundUnit(root, "uBoundUnit", m_form, degree, banded);
  gl::gl.Uniform1f(root.uniform("uPositionWorld"), static_cast<float>(positionWorld(map, height)));
  if (usesDouble(degree)) setNormalBound(root, degree);
  if (!banded) return;
  gpu::bindTexture(4, m_bandBasis, root.uniform("uBandN"));
  gpu::bindTexture(5, m_bandWindow, root.uniform("uBandWindow"));
  gpu::bindTexture(7, m_bandTPrime, root.uniform("uBandTPrime"));
  gpu::bindTexture(8, m_bandTV, root.uniform("uBandTV"));
  gl::gl.Uniform1i(root.uniform("uBandRows"), m_columnBands.bandRows);
}

// root.frag's uGradientError in certified double (lib/normal_bound.glsl, root.frag's
// gradientError): bounds on the errors of ∂g/∂u and ∂g/∂v at a root, each 2d ε max|G|. Every
// coefficient the shaders hold of g, T or T' is within ε max|G| of the exact one, ε = ((5d + 20)
// u + ρ): the contraction's rounding and its bound's terms (setBoundUnit's (2d + 12) u; the
// stage's ρ, relative to a ray's scale, which max|G| bounds) and the evaluation's, (3d + 8) u;
// the derivatives take them through weights whose absolute values sum to at most 2d (M', N').
void GpuRenderer::setNormalBound(gl::Program& root, int degree) {
  const double eps = ((5.0 * degree + 20.0) * 0x1p-53 + m_form.stageError()) * m_form.largestCoefficient();
  const float e = static_cast<float>(std::min(2.0 * degree * eps * (1.0 + 1e-4), 3e38));
  gl::gl.Uniform3f(root.uniform("uGradientError"), e, e, 0.0f);
}

// Certified float from the banded columns (root.frag; lib/contract.glsl's contractCertified):
// E_k = x A_k + y S, A_k = Σ_j N^b_qj |T_pbjk|, S = Σ_j N^b_qj m^b_j, (x, y) = bandBoundUnits
// (core/column_bands.h has the terms).
// Else (double, and composite.frag, nearest.frag) E_k = x a_k + y max_k a_k,
// a_k = Σ_j N_qj B_pjk (boundContract), (x, y) = contractedBoundUnits (core/certified_bound.h).
// shaders/README.md, "Certified float".
void GpuRenderer::setBoundUnit(gl::Program& p, const char* name, const FrustumForm& form, int degree,
                               bool banded) const {
  const double u = usesDouble(degree) ? 0x1p-53 : 0x1p-24;
  if (banded) {
    const BoundUnits units = bandBoundUnits(degree, u, form.stageError());
    gl::gl.Uniform2f(p.uniform(name), static_cast<float>(units.contraction),
                     static_cast<float>(std::min(units.stage, 3e38)));
    return;
  }
  const BoundUnits units = contractedBoundUnits(degree, u, form.stageError());
  gl::gl.Uniform2f(p.uniform(name), static_cast<float>(units.contraction),
                   static_cast<float>(std::min(units.stage, 3e38)));
}

// composite.frag's per-surface uniforms: opacities and materials, the bound's units; and the
// settings it shares with root.frag.
void GpuRenderer::setCompositeUniforms(gl::Program& p, const RenderRequest& req) {
  const int surfaces = static_cast<int>(req.surfaces.size());
  for (int s = 0; s < surfaces; ++s) {
    const RenderSurface& surface = req.surfaces[static_cast<std::size_t>(s)];
    const std::string index = "[" + std::to_string(s) + "]";
    gl::gl.Uniform1f(p.uniform(("uOpacity" + index).c_str()), static_cast<float>(surface.opacity));
    setBoundUnit(p, ("uBoundUnit" + index).c_str(), m_layerForms[static_cast<std::size_t>(s)], req.degree,
                 columnsOnCpu(req.degree)); // composite.frag's BANDED_LAYERS
    setMaterial(p, "uFronts" + index, surface.front);
    setMaterial(p, "uBacks" + index, surface.back);
  }
  gl::gl.Uniform1f(p.uniform("uPositionWidth"), kPositionWidth);
  gl::gl.Uniform1i(p.uniform("uLayers"), req.layers);
  gl::gl.Uniform1i(p.uniform("uLines"), req.intersectionLines ? 1 : 0);
  const glm::vec4 bg(req.shading.background);
  gl::gl.Uniform4f(p.uniform("uBackground"), bg.r, bg.g, bg.b, bg.a);
}

} // namespace sc
