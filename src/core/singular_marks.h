// The singular points drawn on a picture (render --singular, the viewer): each point a disc in
// its kind's colour where it is visible and a ring where the surface hides it, a curve of
// singular points as a thin line of dots. GL-free.
//
// Visible: the ray through the point (the frustum map's inverse) has no crossing of the
// surface before it by more than a pixel's width (core/pick.h: the first root, certified by
// Bernstein arithmetic on the tape, so at any zoom). A pixel: a ray through a node touches
// the surface there (a double root), and the finder's point may sit a fraction of its
// tolerance before it.
#pragma once

#include "core/expr/tape.h"
#include "core/frustum.h"
#include "core/image.h"
#include "core/singular_scene.h"

#include <glm/vec3.hpp>

#include <vector>

namespace sc {

struct SingularMark {
  double x = 0.0, y = 0.0; // pixel coordinates: pixel (i, j) covers [i, i + 1) x [j, j + 1)
  SingularKind kind = SingularKind::Node;
  bool visible = true;
  bool curve = false; // a dot of a curve of singular points
};

// The report's points and curve dots that fall inside the picture, width x height pixels, seen
// through `map` (made for that picture: imageView's camera and aspect).
std::vector<SingularMark> singularMarks(const SingularReport& report, const expr::Tape& formula, const FrustumMap& map,
                                        int width, int height);

// Each kind's colour, display-encoded RGB: node red, isolated yellow, cusp cyan, degenerate
// magenta; curves green.
glm::vec3 singularColor(SingularKind kind, bool curve = false);

// Draws the marks onto an RGBA image (alpha set to 1 under them): discs of `radius` pixels
// (rings where hidden) with a dark outline, curve dots one pixel wide (faint where hidden).
void drawSingularMarks(Image& image, const std::vector<SingularMark>& marks, double radius);
// The disc radius for a picture: 1/110 of its smaller side, at least 3 pixels.
double singularMarkRadius(int width, int height);

} // namespace sc
