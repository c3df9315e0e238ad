// surf's script language (surf 1.0, the program Singular's plot() calls; surf's own examples),
// run into the pictures its save_color_image statements save: each a Scene in surf's view, its
// size and its file. GL-free: app/surf_command.cpp renders them.
//
// What runs: `int double poly polyxyz string` declarations and assignments; numbers, strings and
// polynomials in x, y, z with + - * / ^ (a polynomial divided by a number only), comparisons,
// && || !; sqrt sin cos tan arcsin arccos arctan exp log pow on numbers, itostr,
// rotate(p, angle, xAxis | yAxis | zAxis) and diff(p, x | y | z); `label:` and `if (condition) goto label;`; the
// commands set_size, clear_screen, clear_pixmap, draw_surface, draw_curve (a plane curve in x and
// y: core/plane_curve.h) and save_color_image; surf's globals for the
// size, the view (rot_*, scale_*, origin_*, first/second/third, perspective, spec_z), the
// colours of surfaces 1-9 (surfaceN_red.., insideN_red..), their materials, lights 1-9 and depth
// cueing (core/surf_look.h), the background, the clip ball or cube (radius), antialiasing (a
// box filter of N x N samples); cut_with_plane and cut_with_surface (plane, cutsurface1,
// surf_nr, curve_red.., curve_width) as SurfCut; dither_surface, dither_curve and
// save_dithered_image (core/dither.h). Globals that only tune surf's own rasterizer
// (root_finder, epsilon, antialiasing_threshold, ...) are accepted and have no effect.
// Anything else (a clip cylinder; a `filename` that pipes to a program, unless allowed) is an
// error that names its line: a picture is drawn as the script asks or not at all.
//
// surf's view: x right, y up, z toward the viewer; the shorter image side spans [-10, 10] at the
// origin; parallel projection, or central from (0, 0, spec_z); the surface is translated by
// origin_*, rotated by rot_x, rot_y, rot_z and scaled (divided) by scale_* in the order first,
// second, third (translate, rotate, scale by default); clipped by a ball of `radius` (10).
#pragma once

#include "core/dither.h"
#include "core/scene.h"

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sc {

// "FILE:LINE:COLUMN: what" (FILE the script's origin), then the line and a caret under the
// column where the script's text is known (as the formula language's errors show them).
class SurfScriptError : public std::runtime_error {
public:
  SurfScriptError(const std::string& origin, int line, int column, const std::string& what,
                  const std::string& lineText = "")
      : std::runtime_error(headlineOf(origin, line, column, what) + caretOf(lineText, column)),
        m_headline(headlineOf(origin, line, column, what)), m_caret(caretOf(lineText, column)), m_line(line) {}
  int line() const { return m_line; }
  const std::string& headline() const { return m_headline; } // the first line
  const std::string& caret() const { return m_caret; }       // "\n  LINE\n  ^", or empty

private:
  static std::string headlineOf(const std::string& origin, int line, int column, const std::string& what) {
    return origin + ":" + std::to_string(line) + (column > 0 ? ":" + std::to_string(column) : std::string()) + ": " + what;
  }
  static std::string caretOf(const std::string& text, int column) {
    if (text.empty() || column < 1 || text.size() > 300) return "";
    std::string pad;
    for (int i = 0; i + 1 < column && i < static_cast<int>(text.size()); ++i) pad += text[static_cast<std::size_t>(i)] == '\t' ? '\t' : ' ';
    return "\n  " + text + "\n  " + pad + "^";
  }
  std::string m_headline, m_caret;
  int m_line;
};

// A cut drawn on a surface's picture (cut_with_plane, cut_with_surface): the curve where
// surface `surface` (0-based, scene order: surf_nr - 1) meets formula = 0, in the view's
// coordinates as the scene's formulas are, drawn in `color` (shaded as the surface is) and
// `width` curve widths.
struct SurfCut {
  std::string formula;
  int surface = 0;
  glm::dvec3 color{1.0};
  double width = 1.0; // curve_width
  int line = 0;
};

// A saved picture: a surface scene, or a plane curve (curveFormula not empty; the scene then
// holds only its background and source).
struct SurfImage {
  Scene scene;
  int width = 200, height = 200; // surf's default size
  std::string filename;
  std::string format; // color_file_format: "jpg", "ppm", "png", ...; the file is written as its name says
  int line = 0;       // of the save_color_image (of the draw, for an unsaved drawing)
  int antialiasing = 1; // surf's antialiasing: samples a pixel side (1-8), box-filtered
  bool stereo = false;   // stereo_eye set: surf draws a red-green pair, Surfcast one eye's picture
  std::string curveFormula; // in x and y, in the screen's plane (core/plane_curve.h)
  glm::dvec3 curveColor{1.0};
  double curveWidth = 1.0; // pixels
  std::vector<SurfCut> cuts; // on the surface picture, in the order drawn
  // save_dithered_image: the picture dithered to black and white (core/dither.h), written in
  // ditherFormat (dithered_file_format) where the file's name does not say.
  bool dithered = false;
  DitherOptions dither;
  std::string ditherFormat;
};

// Runs the script; throws SurfScriptError. origin names it in errors. A script that draws a
// surface and saves no image (surf showed it in its window) saves its last drawing as
// unsavedFile, where given (format "png"). A `filename` that pipes to a program ("| command")
// is refused unless allowPipe (the image's filename then keeps it, '|' first).
std::vector<SurfImage> runSurfScript(std::string_view text, const std::string& origin,
                                     const std::string& unsavedFile = "", bool allowPipe = false);

} // namespace sc
