// surf's cuts (cut_with_plane, cut_with_surface: core/surf_script.h's SurfCut) drawn onto a
// rendered surf picture: the curve where a surface meets a plane or another surface, where it
// is seen, in the cut's colour and width, shaded as the surface is (surf's look).
//
// How, as surf draws them (measured on surf-alggeo's pictures: a cut's line narrows where the
// surface turns away, so its width is one in space): a point of the surface is ink where it
// lies within half the cut's width of the cut, W = curve_width * 20 / 273 in surf's units (a
// line curve_width min(w, h) / 273 pixels wide where the surface faces the viewer, as a plane
// curve's: core/plane_curve.h). The distance is |g| / |∇g|: exact for a plane, to first order
// for a surface. The cut surface is rendered alone (and, where other surfaces may hide it, with
// those that are not wholly transparent) at kCutSamples^2 certified hit points a
// pixel, and each pixel takes the cut's colour in the share of its samples that are ink and
// seen, shaded as the surface is. Sampled: a line thinner than a sample spacing (a third of a
// pixel) may break up, and the command says so.
#pragma once

#include "app/render_session.h"
#include "core/image.h"
#include "core/surf_script.h"

namespace sc::app {

inline constexpr int kCutSamples = 3;

// Draws image's cuts onto out (its rendered picture, image.width x image.height); returns the
// pixels inked. Throws UserError (2) for a cut polynomial Surfcast cannot evaluate.
long long drawSurfCuts(const SurfImage& image, Image& out, RenderSession& session);

} // namespace sc::app
