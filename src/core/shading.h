// Two-sided Blinn-Phong shading (docs/method.md §6), the CPU twin of shaders/lib/shading.glsl.
//
// The side of the surface that ∇f points to is the front (for x^2+y^2+z^2-1, the outside);
// the viewer sees the back where ∇f points away from the eye. Each side has its own material,
// as in SURFER. Lights are given in camera space (x right, y up, z toward the viewer), so they
// move with the camera, as in SURFER.
#pragma once

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <vector>

namespace sc {

struct Material {
  glm::dvec3 color{0.9, 0.6, 0.2};
  double ambient = 0.15;
  double diffuse = 0.75;
  double specular = 0.35;
  double shininess = 40.0;
};

struct Light {
  glm::dvec3 direction{0.0, 0.0, 1.0}; // toward the light, camera space; need not be unit
  glm::dvec3 color{1.0};
  // A point light (surf's): at `position` (camera space, from the eye), its direction taken at
  // each hit. Else directional, along `direction`.
  bool point = false;
  glm::dvec3 position{0.0};
};

// The most lights a scene may have: the shaders' light arrays (MAX_LIGHTS, passed to
// lib/shading.glsl as a define) and the scene files' [[light]] limit: nine, as surf has (SURFER 8).
inline constexpr int kMaxLights = 9;

struct ShadingModel {
  Material front{{0.95, 0.62, 0.18}};
  Material back{{0.25, 0.55, 0.85}};
  std::vector<Light> lights;
  glm::dvec4 background{0.13, 0.13, 0.15, 1.0};
  // surf's look (core/surf_script.h). Highlights seen from `highlightPoint` (camera space)
  // rather than along the ray: surf's spectator at spec_z, also in its parallel views.
  bool highlightsFromPoint = false;
  glm::dvec3 highlightPoint{0.0};
  // Depth cueing: the colour times clamp((cueFar - a) / (cueFar - cueNear), 0, 1), a the hit's
  // distance from the eye along the view direction (the colour fades to black, as surf's).
  // Off where cueFar <= cueNear.
  double cueNear = 0.0, cueFar = 0.0;
  bool depthCued() const { return cueFar > cueNear; }

  // Key, fill and rim light, all in front of the surface as seen from the camera.
  static ShadingModel standard();
};

struct CameraFrame {
  glm::dvec3 right, up, forward;
  glm::dvec3 eye; // world space
};

// A camera-space point (x right, y up, z toward the viewer, from the eye) in world space.
glm::dvec3 worldPoint(const glm::dvec3& cameraPoint, const CameraFrame& frame);

// The depth cue's factor at `axial`, the distance from the eye along the view direction (1
// where the model has none).
double depthCue(const ShadingModel& model, double axial);

// A light's direction in world space, unit: camera space (x right, y up, z toward the viewer)
// -> world, x right + y up - z forward. The GPU renderer uploads these (lib/shading.glsl).
glm::dvec3 worldLightDirection(const Light& light, const CameraFrame& frame);

// Color of a hit. gradient: ∇f at the hit (any length, may be zero at singular points);
// toEye: unit vector from the hit toward the viewer; position: the hit, world space (for point
// lights, a highlight point and depth cueing).
glm::dvec3 shadeHit(const ShadingModel& model, const CameraFrame& frame, glm::dvec3 gradient, const glm::dvec3& toEye,
                    const glm::dvec3& position);

// shadeHit for many hits of one view: the lights' world directions once, not per hit (their
// normalisation per hit was a visible share of a CPU render). The same colours, bit for bit.
class HitShader {
public:
  HitShader(const ShadingModel& model, const CameraFrame& frame);
  glm::dvec3 operator()(glm::dvec3 gradient, const glm::dvec3& toEye, const glm::dvec3& position) const;

private:
  const ShadingModel& m_model;
  CameraFrame m_frame;
  std::vector<glm::dvec3> m_directions; // worldLightDirection of each of m_model.lights
  std::vector<glm::dvec3> m_points;     // worldPoint of each point light's position
  glm::dvec3 m_highlightPoint{0.0};
};

// The unit normal facing the viewer used by shadeHit, and whether the back side is seen.
// A zero or non-finite gradient (a singular point) gets the normal toward the eye.
glm::dvec3 facingNormal(glm::dvec3 gradient, const glm::dvec3& toEye, bool& backSide);

} // namespace sc
