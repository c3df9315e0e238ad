// Import of SURFER's .jsurf files (Java properties written by jsurf/SURFER).
//
// Mapping to a Surfcast scene, as jsurf renders the file (its FileFormat and RayCreator): a
// camera-space point p (eye at the origin, looking down -z, y up) is at S T C^-1 p in the
// surface's space, which is Surfcast's world, with
//   T = transform_matrix · rotation_matrix, C = camera_transform,
//   S = surface_transform_matrix · 10^scale_factor (16 numbers each, row-major, applied to
//   column vectors; identity where absent).
// The clip sphere is S's image of the unit ball (so radius 10^scale_factor when there is no
// surface_transform_matrix, which may only rotate, scale uniformly and translate).
//   camera_type ORTHOGRAPHIC_CAMERA (camera_height: the view's height in camera space, default 2)
//   or PERSPECTIVE_CAMERA (camera_fov_y: vertical field of view, default 60)
//   surface_equation, surface_parameter_NAME  -> formula, parameters
//   front_/back_material_color, _ambient_intensity, _diffuse_intensity, _specular_intensity
//   (also SURFER's spelling _specular_iIntensity), _shininess -> materials
//   light_position_i (camera space), light_color_i, light_intensity_i, light_status_i
//                                             -> directional lights toward light_position_i
//   background_color                          -> background
// Every other key is reported back as unsupported (the caller tells the user), never dropped
// silently. sceneToJsurf writes the inverse mapping.
#pragma once

#include "core/scene.h"

#include <string>
#include <vector>

namespace sc {

// Throws SceneError (file:line) for malformed values or a missing surface_equation.
Scene parseJsurf(const std::string& text, const std::string& fileName, std::vector<std::string>& unsupported);
Scene loadJsurf(const std::string& path, std::vector<std::string>& unsupported);

// The scene as a .jsurf that jsurf and SURFER show with the same view, parameters, colours and
// lights (surfcast export --format jsurf, the viewer's Save as .jsurf); parseJsurf reads it back
// to the same scene. Throws std::invalid_argument for what a .jsurf cannot hold (a clip box).
std::string sceneToJsurf(const Scene& scene);

} // namespace sc
