#include "core/surf_look.h"

#include <algorithm>
#include <cmath>

namespace sc {
namespace {

// Where surf's depth cue leaves the colour whole (z, surf's world), measured: the cue's ramp
// on a tilted plane is (z + 14) / 15.3 within 1/255, and independent of the clip radius and
// spec_z.
constexpr double kCueFrontZ = 1.3;

std::string numbered(const std::string& name, int k) { return k == 1 ? name : name + std::to_string(k); }

} // namespace

bool surfFlag(const SurfNumber& number, const std::string& name, bool defaultOn) {
  return number(name, defaultOn ? 0.0 : 1.0) == 0.0;
}

Material surfMaterial(const SurfNumber& number, int k, const glm::dvec3& color) {
  const int illumination = static_cast<int>(number("illumination", 7));
  Material m;
  m.color = color;
  m.ambient = (illumination & 1) ? number(numbered("ambient", k), 25) / 100.0 : 0.0;
  m.diffuse = (illumination & 2) ? number(numbered("diffuse", k), 60) / 100.0 : 0.0;
  m.specular = (illumination & 4) ? number(numbered("reflected", k), 70) / 100.0 : 0.0;
  m.shininess = std::max(0.0, number(numbered("smoothness", k), 20));
  return m;
}

void setSurfLighting(ShadingModel& shading, const SurfNumber& number, double eyeZ) {
  shading.lights.clear();
  for (int k = 1; k <= 9; ++k) {
    const std::string l = "light" + std::to_string(k);
    const double defaultVolume = k == 1 ? 50 : k == 3 ? 70 : k == 8 ? 30 : 0;
    // surf's manual spells it light2_volume in one example, light2_vol in its table.
    const double volume = number(l + "_vol", number(l + "_volume", defaultVolume));
    if (!(volume > 0)) continue;
    const int row = (k - 1) / 3, column = (k - 1) % 3;
    const glm::dvec3 at(number(l + "_x", 100.0 * (column - 1)), number(l + "_y", 100.0 * (1 - row)),
                        number(l + "_z", 100.0));
    Light light;
    light.point = true;
    light.position = at - glm::dvec3(0.0, 0.0, eyeZ);
    light.direction = light.position;
    light.color = glm::dvec3(number(l + "_red", 255), number(l + "_green", 255), number(l + "_blue", 255)) / 255.0 *
                  (std::min(volume, 100.0) / 100.0);
    shading.lights.push_back(light);
  }
  shading.highlightsFromPoint = true;
  shading.highlightPoint = glm::dvec3(0.0, 0.0, number("spec_z", 25) - eyeZ);
  shading.cueNear = shading.cueFar = 0.0;
  if (surfFlag(number, "depth_cueing", true)) {
    const double mist = std::min(number("depth_value", -14), kCueFrontZ - 1.0);
    shading.cueNear = eyeZ - kCueFrontZ; // the axial distance of surf's z: eyeZ - z
    shading.cueFar = eyeZ - mist;
  }
}

} // namespace sc
