#include "core/shading.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace sc {

ShadingModel ShadingModel::standard() {
  ShadingModel m;
  m.lights = {
      {{-0.4, 0.6, 1.0}, {0.75, 0.75, 0.75}}, // key: upper left, in front
      {{0.8, 0.1, 0.6}, {0.35, 0.35, 0.38}},  // fill: right
      {{0.0, -0.7, 0.4}, {0.18, 0.18, 0.2}},  // from below, for the undersides
  };
  return m;
}

glm::dvec3 facingNormal(glm::dvec3 gradient, const glm::dvec3& toEye, bool& backSide) {
  const double len = glm::length(gradient);
  if (!(len > 0.0) || !std::isfinite(len)) {
    backSide = false;
    return toEye;
  }
  glm::dvec3 n = gradient / len;
  backSide = glm::dot(n, toEye) < 0.0;
  return backSide ? -n : n;
}

glm::dvec3 worldLightDirection(const Light& light, const CameraFrame& frame) {
  return glm::normalize(light.direction.x * frame.right + light.direction.y * frame.up -
                        light.direction.z * frame.forward);
}

glm::dvec3 worldPoint(const glm::dvec3& c, const CameraFrame& frame) {
  return frame.eye + c.x * frame.right + c.y * frame.up - c.z * frame.forward;
}

double depthCue(const ShadingModel& model, double axial) {
  if (!model.depthCued()) return 1.0;
  return std::clamp((model.cueFar - axial) / (model.cueFar - model.cueNear), 0.0, 1.0);
}

namespace {

// x^s for the specular term: by repeated squaring where s is a whole number up to 1024 (the
// materials of our gallery and of SURFER files are), else std::pow, which was a visible share
// of a CPU render; six to ten multiplications are a tenth of it. Both round within a few
// ulps of x^s, far below the 1/255 of a colour step.
double specularPower(double x, double s) {
  if (!(s >= 0.0 && s <= 1024.0 && s == std::floor(s))) return std::pow(x, s);
  double result = 1.0;
  for (auto n = static_cast<unsigned>(s); n > 0; n >>= 1) {
    if (n & 1u) result *= x;
    x *= x;
  }
  return result;
}

} // namespace

HitShader::HitShader(const ShadingModel& model, const CameraFrame& frame) : m_model(model), m_frame(frame) {
  m_directions.reserve(model.lights.size());
  for (const Light& light : model.lights) {
    m_directions.push_back(worldLightDirection(light, frame));
    m_points.push_back(worldPoint(light.position, frame));
  }
  m_highlightPoint = worldPoint(model.highlightPoint, frame);
}

glm::dvec3 HitShader::operator()(glm::dvec3 gradient, const glm::dvec3& toEye, const glm::dvec3& position) const {
  bool back = false;
  const glm::dvec3 n = facingNormal(gradient, toEye, back);
  const Material& mat = back ? m_model.back : m_model.front;
  const glm::dvec3 viewer = m_model.highlightsFromPoint ? glm::normalize(m_highlightPoint - position) : toEye;
  glm::dvec3 color = mat.ambient * mat.color;
  for (std::size_t i = 0; i < m_directions.size(); ++i) {
    const glm::dvec3 l = m_model.lights[i].point ? glm::normalize(m_points[i] - position) : m_directions[i];
    const double diffuse = std::max(glm::dot(n, l), 0.0);
    if (diffuse <= 0.0) continue;
    const glm::dvec3 h = glm::normalize(l + viewer);
    const double specular = specularPower(std::max(glm::dot(n, h), 0.0), mat.shininess);
    color += m_model.lights[i].color * (mat.diffuse * diffuse * mat.color + mat.specular * specular);
  }
  color = glm::clamp(color, 0.0, 1.0);
  if (m_model.depthCued()) color *= depthCue(m_model, glm::dot(position - m_frame.eye, m_frame.forward));
  return color;
}

glm::dvec3 shadeHit(const ShadingModel& model, const CameraFrame& frame, glm::dvec3 gradient, const glm::dvec3& toEye,
                    const glm::dvec3& position) {
  return HitShader(model, frame)(gradient, toEye, position);
}

} // namespace sc
