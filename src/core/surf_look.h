// surf's look, as surf-alggeo 1.0.6 draws it: its materials, its nine point lights, the
// spectator its highlights are seen from, and its depth cueing, for the scenes of
// core/surf_script.h. The defaults were measured on surf-alggeo-nox's pictures of a sphere
// (they differ from surf's manual): ambient 25, diffuse 60, reflected 70, smoothness 20; lights
// on a 3 x 3 grid at (100 (column - 1), 100 (1 - row), 100), light k at row (k - 1) / 3, column
// (k - 1) % 3, volumes 50 (light 1), 70 (light 3) and 30 (light 8), the others off; highlights
// seen from (0, 0, spec_z) also in parallel views; depth cueing on, the colour times
// (z - depth_value) / (1.3 - depth_value) below z = 1.3, depth_value -14. With these,
// Surfcast's Blinn-Phong (core/shading.h: ambient a C + sum over lights of
// v (d (n.l) C + r (n.h)^s)) matched surf's sphere to 0.98/255 rms, 4/255 at most.
#pragma once

#include "core/shading.h"

#include <functional>
#include <string>

namespace sc {

// A script's number by name, or the fallback where the script did not set it.
using SurfNumber = std::function<double(const std::string& name, double fallback)>;

// A yes/no global: on where it is surf's yes, which is 0 (no is 1: surf-alggeo draws
// depth_cueing = 1 as depth_cueing = no); defaultOn where the script did not set it.
bool surfFlag(const SurfNumber& number, const std::string& name, bool defaultOn);

// Surface k's (1..9) material in colour c: ambientK, diffuseK, reflectedK, smoothnessK (no
// suffix for surface 1), the terms `illumination` leaves out (ambient_light 1, diffuse_light 2,
// reflected_light 4) set to 0.
Material surfMaterial(const SurfNumber& number, int surface, const glm::dvec3& color);

// surf's lights, highlight point and depth cue into shading, for a camera at (0, 0, eyeZ)
// looking down -z (surf's world is the camera's space shifted by eyeZ).
void setSurfLighting(ShadingModel& shading, const SurfNumber& number, double eyeZ);

} // namespace sc
