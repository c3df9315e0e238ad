// Import of SURFER's .jsurf files (Java properties written by jsurf/SURFER).
//
// Mapping to a Surfcast scene:
//   surface_equation, surface_parameter_NAME  -> formula, parameters
//   scale_factor s                            -> clip sphere of radius 10^s (SURFER's visible ball)
//   rotation_matrix (16 numbers, row-major)   -> the camera turned by its inverse around the ball:
//                                                 the surface seen as SURFER shows it rotated
//   camera_type ORTHOGRAPHIC_CAMERA / PERSPECTIVE_CAMERA, camera_height, camera_fov_y
//                                             -> projection; the height is in units of the ball's
//                                                radius (2 = the ball fills the view)
//   front_/back_material_color, _ambient_intensity, _diffuse_intensity, _specular_intensity
//   (also SURFER's spelling _specular_iIntensity), _shininess -> materials
//   light_position_i (camera space), light_color_i, light_intensity_i, light_status_i
//                                             -> directional lights toward light_position_i
//   background_color                          -> background
// Every other key is reported back as unsupported (the caller tells the user), never dropped
// silently.
#pragma once

#include "core/scene.h"

#include <string>
#include <vector>

namespace sc {

// Throws SceneError (file:line) for malformed values or a missing surface_equation.
Scene parseJsurf(const std::string& text, const std::string& fileName, std::vector<std::string>& unsupported);
Scene loadJsurf(const std::string& path, std::vector<std::string>& unsupported);

} // namespace sc
