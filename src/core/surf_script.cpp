#include "core/surf_script.h"

#include "core/number_text.h"
#include "core/surf_look.h"
#include "core/surf_tokens.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <cmath>
#include <functional>
#include <map>
#include <optional>

namespace sc {
namespace {

// A value: a number, a string, a polynomial (formula text in Surfcast's syntax, x y z its
// variables) or a symbol (a name surf gives a meaning to: yes, jpg, xAxis, d_chain_bisection).
struct Value {
  enum Kind { Number, String, Poly, Symbol } kind = Number;
  double number = 0.0;
  std::string text;
};

Value numberValue(double v) { return {Value::Number, v, ""}; }

// Names that stand for numbers in surf (its tables of constants).
std::optional<double> constantNamed(const std::string& n) {
  static const std::map<std::string, double, std::less<>> kConstants{
      // yes and no: surf's own values, measured (10 * yes is 0, 10 * no is 10; surfFlag).
      {"yes", 0},           {"no", 1},          {"parallel", 0},       {"central", 1}, {"translate", 0},
      {"rotate", 1},        {"scale", 2},       {"ball", 0},  {"sphere", 0}, {"cube", 4},    {"none", 5},
      {"cylinder_xaxis", 1}, {"cylinder_yaxis", 2}, {"cylinder_zaxis", 3}, {"ambient_light", 1}, {"diffuse_light", 2},
      {"reflected_light", 4}, {"transmitted_light", 8}, {"floyd_steinberg_filter", 0}, {"jarvis_judis_ninke_filter", 1},
      {"stucki_filter", 2}, {"clustered_dot_ordered_dither", 3}, {"dispersed_dot_ordered_dither", 4}, {"dot_diffusion", 5},
      {"smooth_dot_diffusion", 6}, {"pattern_4x4", 0}, {"pattern_8x8", 1}, {"pattern_16x16", 2}, {"res_75dpi", 0},
      {"res_100dpi", 1}, {"res_150dpi", 2}, {"res_300dpi", 3}, {"res_600dpi", 4}, {"res_1200dpi", 5}};
  const auto it = kConstants.find(n);
  return it == kConstants.end() ? std::nullopt : std::optional<double>(it->second);
}

// The defaults of surf's colour globals, which a script may read before it sets them
// (steiner.pic: curve_red = surface_red): surfaceN_red.. (123, 104, 238), insideN_red..
// (230, 180, 30), curve_red.. (255), background_red.. (0).
std::optional<double> surfDefault(const std::string& n) {
  static const char* kChannels[] = {"_red", "_green", "_blue"};
  for (int c = 0; c < 3; ++c) {
    const std::string channel = kChannels[c];
    if (!n.ends_with(channel)) continue;
    const std::string base = n.substr(0, n.size() - channel.size());
    const auto numbered = [&](const std::string& stem) {
      if (!base.starts_with(stem)) return false;
      const std::string k = base.substr(stem.size());
      return k.empty() || (k.size() == 1 && k[0] >= '2' && k[0] <= '9');
    };
    if (numbered("surface")) return std::array<double, 3>{123, 104, 238}[c];
    if (numbered("inside")) return std::array<double, 3>{230, 180, 30}[c];
    if (base == "curve") return 255.0;
    if (base == "background") return 0.0;
  }
  return std::nullopt;
}

constexpr std::size_t kLongestText = 1000000;
// What a script may do, so that a loop without an end stops with an error, soon: statements
// run (an animation of 100 frames runs a few thousand), and pictures drawn.
constexpr long long kMostStatements = 200000;
constexpr int kMostDrawings = 10000;

// A setting as an int, truncated, any double (1e300 or NaN from a script) held within int's
// range: the checks after it refuse what is out of theirs.
int whole(double v) { return std::isnan(v) ? -1 : static_cast<int>(std::clamp(std::trunc(v), -1e9, 1e9)); }

class Interpreter {
public:
  Interpreter(std::string_view text, std::vector<Token> tokens, const std::string& origin, bool allowPipe)
      : m_text(text), m_t(std::move(tokens)), m_origin(origin), m_allowPipe(allowPipe) {
    for (std::size_t i = 0; i + 1 < m_t.size(); ++i)
      if (m_t[i].kind == Token::Name && isPunct(i + 1, ":") && (i == 0 || isPunct(i - 1, ";") || isPunct(i - 1, ":")))
        m_labels[m_t[i].text] = i + 2;
  }

  std::vector<SurfImage> run(const std::string& unsavedFile) {
    long long executed = 0;
    while (m_t[m_pos].kind != Token::End) {
      if (++executed > kMostStatements) fail("the script runs more than 200000 statements (a goto loop?)");
      statement();
    }
    // A script that draws and saves nothing (surf showed it in its window): its last picture.
    if (m_images.empty() && m_drawn && !unsavedFile.empty()) {
      m_images.push_back(*m_drawn);
      m_images.back().filename = unsavedFile;
      m_images.back().format = "png";
    }
    return std::move(m_images);
  }

private:
  [[noreturn]] void fail(const std::string& what) const {
    const Token& t = m_t[m_pos];
    throw SurfScriptError(m_origin, t.line, t.column, what, lineOf(m_text, t.line));
  }
  bool isPunct(std::size_t i, const char* p) const { return m_t[i].kind == Token::Punct && m_t[i].text == p; }
  bool accept(const char* p) {
    if (!isPunct(m_pos, p)) return false;
    ++m_pos;
    return true;
  }
  void expect(const char* p) {
    if (!accept(p)) fail(std::string("expected '") + p + "' before '" + m_t[m_pos].text + "'");
  }
  std::string name() {
    if (m_t[m_pos].kind != Token::Name) fail("expected a name before '" + m_t[m_pos].text + "'");
    return m_t[m_pos++].text;
  }

  void statement() {
    if (accept(";")) return;
    const std::string word = name();
    if (accept(":")) return; // a label
    if (word == "if") return conditional();
    if (word == "int" || word == "double" || word == "poly" || word == "polyxyz" || word == "string") {
      const std::string type = word == "polyxyz" ? "poly" : word;
      const std::string var = name();
      m_types[var] = type;
      Value v = type == "poly" ? Value{Value::Poly, 0.0, "0"} : word == "string" ? Value{Value::String, 0.0, ""}
                                                                                  : numberValue(0.0);
      if (accept("=")) v = expression();
      assign(var, v);
      expect(";");
      return;
    }
    if (accept("=")) {
      assign(word, expression());
      expect(";");
      return;
    }
    if (!isPunct(m_pos, ";")) fail("expected '=' or ';' after '" + word + "'");
    command(word); // at its ';', so that its errors name its line
    ++m_pos;
  }

  void conditional() {
    expect("(");
    const Value c = expression();
    expect(")");
    if (name() != "goto") fail("surf's if takes 'goto LABEL' only");
    const std::string label = name();
    expect(";");
    if (c.kind != Value::Number) fail("an if's condition must be a number");
    if (c.number == 0.0) return;
    const auto it = m_labels.find(label);
    if (it == m_labels.end()) fail("no label '" + label + "'");
    m_pos = it->second;
  }

  void assign(const std::string& var, Value v) {
    // A string or polynomial doubled in a loop outgrows memory in a few dozen steps.
    if (v.text.size() > kLongestText) fail("'" + var + "' grows past a million characters");
    const auto type = m_types.find(var);
    if (type != m_types.end()) {
      const std::string& t = type->second;
      if (t == "poly" && v.kind == Value::Number) v = {Value::Poly, 0.0, termText(v.number)};
      if ((t == "int" || t == "double") && v.kind != Value::Number) fail("'" + var + "' is a number");
      if (t == "poly" && v.kind != Value::Poly) fail("'" + var + "' is a polynomial");
      if (t == "string" && v.kind != Value::String) fail("'" + var + "' is a string");
      if (t == "int") v.number = std::trunc(v.number);
    }
    m_values[var] = v;
  }

  static std::string polyText(const Value& v) { return v.kind == Value::Poly ? "(" + v.text + ")" : termText(v.number); }

  Value expression() { return orExpr(); }
  Value orExpr() {
    Value a = andExpr();
    while (accept("||")) a = numberValue(truth(a) || truth(andExpr()));
    return a;
  }
  Value andExpr() {
    Value a = comparison();
    while (accept("&&")) {
      const Value b = comparison();
      a = numberValue(truth(a) && truth(b));
    }
    return a;
  }
  bool truth(const Value& v) {
    if (v.kind != Value::Number) fail("&&, || and ! take numbers");
    return v.number != 0.0;
  }
  Value comparison() {
    Value a = additive();
    for (const char* op : {"==", "!=", "<=", ">=", "<", ">"})
      if (accept(op)) {
        const Value b = additive();
        if (a.kind != Value::Number || b.kind != Value::Number) fail(std::string(op) + " compares numbers");
        const std::string o = op;
        const double x = a.number, y = b.number;
        return numberValue(o == "==" ? x == y : o == "!=" ? x != y : o == "<=" ? x <= y : o == ">=" ? x >= y
                                                                        : o == "<" ? x < y : x > y);
      }
    return a;
  }
  // A left-associative level: next (op next)..., op `first` or `second` (one character each).
  Value leftAssociative(Value (Interpreter::*next)(), const char* first, const char* second) {
    Value a = (this->*next)();
    for (;;) {
      const bool isFirst = accept(first);
      if (!isFirst && !accept(second)) return a;
      const Value b = (this->*next)();
      a = arithmetic(a, b, isFirst ? first[0] : second[0]);
    }
  }
  Value additive() { return leftAssociative(&Interpreter::multiplicative, "+", "-"); }
  Value multiplicative() { return leftAssociative(&Interpreter::power, "*", "/"); }
  // surf's ^ (measured on surf-alggeo): left-associative, and below the signs: -x^2 is (-x)^2
  // and 2^3^2 is 64. A script written for surf depends on it.
  Value power() { return leftAssociative(&Interpreter::unary, "^", "^"); }
  Value unary() {
    if (++m_unary > 256) fail("more than 256 signs in a row");
    struct Leave {
      int& n;
      ~Leave() { --n; }
    } leave{m_unary};
    if (accept("-")) return arithmetic(numberValue(0.0), unary(), '-');
    if (accept("+")) return unary();
    if (accept("!")) return numberValue(!truth(unary()));
    return primary();
  }

  Value arithmetic(const Value& a, const Value& b, char op) {
    if (a.kind == Value::Number && b.kind == Value::Number) {
      const double x = a.number, y = b.number;
      if (op == '/' && y == 0.0) fail("division by zero");
      return numberValue(op == '+' ? x + y : op == '-' ? x - y : op == '*' ? x * y : op == '/' ? x / y : std::pow(x, y));
    }
    if (op == '+' && a.kind == Value::String && b.kind == Value::String) return {Value::String, 0.0, a.text + b.text};
    if (op == '+' && a.kind == Value::Symbol && b.kind == Value::Symbol) return {Value::Symbol, 0.0, a.text + "+" + b.text};
    const bool polys = (a.kind == Value::Poly || a.kind == Value::Number) && (b.kind == Value::Poly || b.kind == Value::Number);
    if (!polys) fail(std::string("'") + op + "' cannot combine these values");
    if (op == '/' && b.kind != Value::Number) fail("a polynomial can be divided by a number only");
    if (op == '^' && (b.kind != Value::Number || b.number < 0 || b.number != std::floor(b.number)))
      fail("a polynomial's power must be a non-negative whole number");
    return {Value::Poly, 0.0, polyText(a) + op + polyText(b)};
  }

  Value primary() {
    const Token& t = m_t[m_pos];
    if (accept("(")) {
      // Deeper nesting than any script writes would overflow the stack of this descent.
      if (++m_depth > 256) fail("parentheses nested more than 256 deep");
      const Value v = expression();
      --m_depth;
      expect(")");
      return v;
    }
    ++m_pos;
    if (t.kind == Token::Number) return numberValue(t.number);
    if (t.kind == Token::String) return {Value::String, 0.0, t.text};
    if (t.kind != Token::Name) {
      --m_pos;
      fail("expected a value before '" + t.text + "'");
    }
    if (isPunct(m_pos, "(")) return call(t.text);
    if (t.text == "x" || t.text == "y" || t.text == "z") return {Value::Poly, 0.0, t.text};
    const auto it = m_values.find(t.text);
    if (it != m_values.end()) return it->second;
    if (const auto c = constantNamed(t.text)) return numberValue(*c);
    if (const auto d = surfDefault(t.text)) return numberValue(*d); // an unset global reads as its default
    return {Value::Symbol, 0.0, t.text};
  }

  Value call(const std::string& f) {
    expect("(");
    if (++m_depth > 256) fail("parentheses nested more than 256 deep");
    std::vector<Value> args;
    if (!accept(")")) {
      do args.push_back(expression());
      while (accept(","));
      expect(")");
    }
    --m_depth;
    static const std::map<std::string, double (*)(double), std::less<>> kFunctions{
        {"sqrt", [](double v) { return std::sqrt(v); }},   {"sin", [](double v) { return std::sin(v); }},
        {"cos", [](double v) { return std::cos(v); }},     {"tan", [](double v) { return std::tan(v); }},
        {"arcsin", [](double v) { return std::asin(v); }}, {"arccos", [](double v) { return std::acos(v); }},
        {"arctan", [](double v) { return std::atan(v); }}, {"exp", [](double v) { return std::exp(v); }},
        {"log", [](double v) { return std::log(v); }},     {"abs", [](double v) { return std::fabs(v); }}};
    const auto numbers = [&](std::size_t n) {
      if (args.size() != n) fail(f + " takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s"));
      for (const Value& a : args)
        if (a.kind != Value::Number) fail(f + " takes numbers");
    };
    if (const auto it = kFunctions.find(f); it != kFunctions.end()) {
      numbers(1);
      const double r = it->second(args[0].number);
      if (!std::isfinite(r)) fail(f + "(" + exactDecimal(args[0].number) + ") is not a finite number");
      return numberValue(r);
    }
    if (f == "pow") {
      numbers(2);
      return numberValue(std::pow(args[0].number, args[1].number));
    }
    if (f == "itostr") {
      numbers(1);
      if (!(std::fabs(args[0].number) < 1e15)) fail("itostr takes a whole number below 1e15");
      return {Value::String, 0.0, std::to_string(static_cast<long long>(std::trunc(args[0].number)))};
    }
    if (f == "rotate") return rotated(args);
    if (f == "diff") return derivative(args);
    fail("'" + f + "' is not a function surfcast knows (surf's: sqrt sin cos tan arcsin arccos arctan exp log pow "
         "itostr rotate diff)");
  }

  // rotate(p, angle, axis): p rotated by the angle about the axis, p(R^-1 x).
  Value rotated(const std::vector<Value>& args) {
    if (args.size() != 3 || (args[0].kind != Value::Poly && args[0].kind != Value::Number) ||
        args[1].kind != Value::Number || args[2].kind != Value::Symbol)
      fail("rotate takes a polynomial, an angle and xAxis, yAxis or zAxis");
    const std::string& axis = args[2].text;
    const int a = axis == "xAxis" ? 0 : axis == "yAxis" ? 1 : axis == "zAxis" ? 2 : -1;
    if (a < 0) fail("rotate's axis is xAxis, yAxis or zAxis, not '" + axis + "'");
    if (args[0].kind == Value::Number) return {Value::Poly, 0.0, termText(args[0].number)};
    // surf turns about y the other way, in rotate() as in rot_y (measured: an ellipsoid off the
    // origin in z, rotate(e, 0.7, yAxis) matches surf-alggeo's only so).
    const double angle = a == 1 ? -args[1].number : args[1].number;
    return {Value::Poly, 0.0, substitutedAffine(args[0].text, glm::transpose(surfRotation(a, angle)), glm::dvec3(0.0))};
  }

  // diff(p, x | y | z): the partial derivative, expanded (surf_tokens.h).
  Value derivative(const std::vector<Value>& args) {
    if (args.size() != 2 || (args[0].kind != Value::Poly && args[0].kind != Value::Number) ||
        args[1].kind != Value::Poly || (args[1].text != "x" && args[1].text != "y" && args[1].text != "z"))
      fail("diff takes a polynomial and x, y or z");
    if (args[0].kind == Value::Number) return {Value::Poly, 0.0, "0"};
    try {
      return {Value::Poly, 0.0, derivativeText(args[0].text, args[1].text[0] - 'x')};
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
  }

private:
  double number(const std::string& n, double fallback) const {
    const auto it = m_values.find(n);
    if (it == m_values.end()) return constantNamed(n).value_or(fallback);
    if (it->second.kind == Value::Symbol) return constantNamed(it->second.text).value_or(fallback);
    return it->second.kind == Value::Number ? it->second.number : fallback;
  }
  // number() as surf_look.h takes it.
  SurfNumber lookup() const {
    return [this](const std::string& n, double fallback) { return number(n, fallback); };
  }
  std::string symbol(const std::string& n) const {
    const auto it = m_values.find(n);
    return it == m_values.end() ? "" : it->second.text;
  }

  void command(const std::string& c) {
    if (c == "set_size" || c == "clear_screen" || c == "clear_pixmap") return;
    if (c == "draw_surface" || c == "draw_curve") {
      if (++m_drawings > kMostDrawings) fail("the script draws more than 10000 pictures (a goto loop?)");
      m_size = {whole(number("width", 200)), whole(number("height", 200))};
      if (m_size.first < 1 || m_size.second < 1 || m_size.first > 16384 || m_size.second > 16384)
        fail("width and height must be 1 to 16384");
      m_drawn = c == "draw_curve" ? curve() : surfaceDrawing();
      m_drawn->line = m_t[m_pos - 1].line;
      return;
    }
    if (c == "save_color_image") return save();
    if (c == "cut_with_plane" || c == "cut_with_surface") return cut(c == "cut_with_plane" ? "plane" : "cutsurface1");
    if (c == "dither_surface" || c == "dither_curve") return ditherDrawing();
    if (c == "save_dithered_image") return save(true);
    static const char* kNotYet[] = {"save_three_d_image", "draw_plane"};
    for (const char* n : kNotYet)
      if (c == n)
        fail("'" + c + "' is not supported by surfcast surf yet (draw_surface, draw_curve and save_color_image are)");
    fail("'" + c + "' is not a command surfcast surf knows");
  }

  // A cut of the drawn surface picture by `var` (plane or cutsurface1), in the surface's view.
  void cut(const std::string& var) {
    if (!m_drawn || !m_drawn->curveFormula.empty()) fail("a cut needs a surface drawn first (draw_surface)");
    const auto it = m_values.find(var);
    if (it == m_values.end() || it->second.kind != Value::Poly) fail("a cut needs " + var + " = POLYNOMIAL;");
    const int nr = whole(number("surf_nr", number("surface_n", 1))); // surf's examples spell it surface_n too
    const int count = 1 + static_cast<int>(m_drawn->scene.moreSurfaces.size());
    if (nr < 1 || nr > count) fail("surf_nr is " + std::to_string(nr) + ": the picture has surfaces 1 to " + std::to_string(count));
    glm::dmat3 a(1.0);
    glm::dvec3 b(0.0);
    inverseView(viewRotation(), a, b);
    SurfCut c;
    c.formula = substitutedAffine(compactText(it->second.text), a, b);
    c.surface = nr - 1;
    c.color = glm::dvec3(number("curve_red", 255), number("curve_green", 255), number("curve_blue", 255)) / 255.0;
    c.width = number("curve_width", 1);
    if (!(c.width > 0 && c.width <= 100)) fail("curve_width must be above 0 and at most 100");
    c.line = m_t[m_pos - 1].line;
    m_drawn->cuts.push_back(c);
  }

  // dither_surface / dither_curve: the drawing's dithering, as the dither window's globals say.
  void ditherDrawing() {
    if (!m_drawn) fail("dithering before draw_surface or draw_curve: nothing is drawn");
    DitherOptions& d = m_drawn->dither;
    d.method = whole(number("dithering_method", 1));
    if (d.method < 0 || d.method > 4)
      fail("dithering_method " + std::to_string(d.method) + ": surfcast dithers with floyd_steinberg_filter, "
           "jarvis_judis_ninke_filter, stucki_filter, clustered_dot_ordered_dither or dispersed_dot_ordered_dither");
    d.serpentine = surfFlag(lookup(), "serpentine_raster", true);
    d.patternSize = whole(number("pattern_size", 1));
    d.gamma = surfFlag(lookup(), "tone_scale_adjustment", true) ? number("gamma", 1.3) : 1.0;
    static const int kDpi[] = {75, 100, 150, 300, 600, 1200};
    d.dotsPerInch = kDpi[std::clamp(whole(number("resolution", 3)), 0, 5)];
    d.background = number("background", 1.0);
    const glm::dvec4 bg = m_drawn->scene.shading.background;
    for (int c = 0; c < 3; ++c) d.backgroundColor[c] = static_cast<float>(bg[c]);
    m_drawn->dithered = true;
  }

  void save(bool dithered = false) {
    if (!m_drawn) fail("save_color_image before draw_surface or draw_curve: nothing is drawn");
    if (dithered && !m_drawn->dithered) fail("save_dithered_image before dither_surface or dither_curve");
    const auto it = m_values.find("filename");
    if (it == m_values.end() || it->second.kind != Value::String || it->second.text.empty())
      fail("save_color_image needs filename = \"FILE\";");
    const std::string& file = it->second.text;
    if (file.front() == '|' && !m_allowPipe)
      fail("filename pipes to a program ('" + file + "'): give a file name (.jpg, .png, .ppm, .tif), or run with "
           "--allow-pipe to let the script run that command");
    m_images.push_back(*m_drawn);
    m_images.back().filename = file;
    m_images.back().format = symbol("color_file_format");
    m_images.back().dithered = dithered;
    if (dithered) {
      const std::string a = symbol("dithered_file_format"), b = symbol("dither_file_format");
      m_images.back().ditherFormat = !a.empty() ? a : !b.empty() ? b : "xbm"; // surf's default: xbm
    }
    m_images.back().line = m_t[m_pos - 1].line;
  }

  // The scene surf would draw now (the header comment's view).
  Scene scene() const {
    Scene s;
    s.name = "surf";
    s.title = "surf script " + m_origin;
    s.source = m_origin;
    glm::dmat3 a(1.0);
    glm::dvec3 b(0.0);
    inverseView(viewRotation(), a, b);
    for (int i = 1; i <= 9; ++i) {
      const std::string key = i == 1 ? "surface" : "surface" + std::to_string(i);
      const auto it = m_values.find(key);
      if (it == m_values.end() || it->second.kind != Value::Poly) continue;
      SceneSurface surface;
      surface.formula = substitutedAffine(compactText(it->second.text), a, b);
      const std::string in = i == 1 ? "inside" : "inside" + std::to_string(i);
      surface.front = surfMaterial(lookup(), i, glm::dvec3(number(key + "_red", 123), number(key + "_green", 104),
                                                          number(key + "_blue", 238)) / 255.0);
      surface.back = surfMaterial(lookup(), i, glm::dvec3(number(in + "_red", 230), number(in + "_green", 180),
                                                         number(in + "_blue", 30)) / 255.0);
      const double transparence = number(i == 1 ? "transparence" : "transparence" + std::to_string(i), 0);
      surface.opacity = std::clamp(1.0 - transparence / 100.0, 0.0, 1.0);
      if (s.formula.empty()) {
        s.formula = surface.formula;
        s.shading.front = surface.front;
        s.shading.back = surface.back;
        s.opacity = surface.opacity;
      } else {
        s.moreSurfaces.push_back(surface);
      }
    }
    if (s.formula.empty()) fail("draw_surface without surface = POLYNOMIAL;");
    s.shading.background = background();
    const int clip = whole(number("clip", 0));
    // surf-alggeo 1.0.6 saves nothing for the cylinder names and draws no cylinder for 1..3.
    if (clip >= 1 && clip <= 3) fail("surfcast surf clips by a ball, a cube or none, not a cylinder");
    s.clip.shape = clip == 4 ? ClipShape::Box : clip == 5 ? ClipShape::None : ClipShape::Sphere;
    s.clip.center = glm::dvec3(number("center_x", 0), number("center_y", 0), number("center_z", 0));
    s.clip.radius = number("radius", 10);
    s.clip.halfExtent = glm::dvec3(s.clip.radius);
    if (!(s.clip.radius > 0)) fail("radius must be above 0");
    s.camera = camera();
    setSurfLighting(s.shading, lookup(),
                    s.camera->eye.z);
    return s;
  }

  // T^-1, the surface's steps undone: the inverse steps in reverse order, composed as
  // x -> A x + b, with the rotation r.
  void inverseView(const glm::dmat3& r, glm::dmat3& a, glm::dvec3& b) const {
    const glm::dvec3 origin(number("origin_x", 0), number("origin_y", 0), number("origin_z", 0));
    const glm::dvec3 scale(number("scale_x", 1), number("scale_y", 1), number("scale_z", 1));
    const int order[3] = {whole(number("third", 2)), whole(number("second", 1)), whole(number("first", 0))};
    for (int step : order) { // x -> step^-1 (current): the later steps' inverses first
      glm::dmat3 m(1.0);
      glm::dvec3 t(0.0);
      if (step == 0) t = -origin;
      else if (step == 1) m = glm::transpose(r);
      else m = glm::dmat3(scale.x, 0, 0, 0, scale.y, 0, 0, 0, scale.z); // scale divides the surface
      a = m * a;
      b = m * b + t;
    }
  }

  // background_red.. (black by default) where do_background is yes (its default), else black;
  // opaque.
  glm::dvec4 background() const {
    if (!surfFlag(lookup(), "do_background", true))
      return glm::dvec4(0.0, 0.0, 0.0, 1.0);
    return glm::dvec4(number("background_red", 0), number("background_green", 0), number("background_blue", 0),
                      255.0) / 255.0;
  }

  // A surface's drawing: scene() at the size.
  SurfImage surfaceDrawing() const {
    SurfImage image;
    image.scene = scene();
    image.width = m_size.first;
    image.height = m_size.second;
    image.antialiasing = std::clamp(whole(number("antialiasing", 1)), 1, 8);
    image.stereo = number("stereo_eye", 0) != 0.0;
    return image;
  }

  // A plane curve's drawing: `curve` in the plane of the screen, moved by the steps' plane part
  // (rot_z, scale_x and _y, origin_x and _y; surf ignores rot_x and rot_y for curves), in
  // curve_red.. (255, 255, 255) and curve_width pixels (1) on the background.
  SurfImage curve() const {
    const auto it = m_values.find("curve");
    if (it == m_values.end() || it->second.kind != Value::Poly) fail("draw_curve without curve = POLYNOMIAL;");
    SurfImage image;
    image.width = m_size.first;
    image.height = m_size.second;
    glm::dmat3 a(1.0);
    glm::dvec3 b(0.0);
    inverseView(surfRotation(2, number("rot_z", 0)), a, b);
    image.curveFormula = substitutedAffine(it->second.text, a, b);
    image.curveColor =
        glm::dvec3(number("curve_red", 255), number("curve_green", 255), number("curve_blue", 255)) / 255.0;
    image.curveWidth = number("curve_width", 1);
    if (!(image.curveWidth > 0 && image.curveWidth <= 100)) fail("curve_width must be above 0 and at most 100");
    image.scene.name = "surf";
    image.scene.source = m_origin;
    image.scene.shading.background = background();
    return image;
  }

  // surf's view of a width x height image: the shorter side spans [-10, 10] at the origin, seen
  // along -z, parallel or from (0, 0, spec_z).
  Camera camera() const {
    Camera c;
    const double w = std::max(1, m_size.first), h = std::max(1, m_size.second);
    const double halfHeight = 10.0 * std::max(1.0, h / w);
    const double specZ = number("spec_z", 25);
    c.target = glm::dvec3(0.0);
    c.up = glm::dvec3(0.0, 1.0, 0.0);
    if (whole(number("perspective", 0)) == 1) {
      if (!(specZ > 0)) fail("spec_z must be above 0");
      c.projection = Projection::Perspective;
      c.eye = glm::dvec3(0.0, 0.0, specZ);
      c.fovYDegrees = 2.0 * std::atan(halfHeight / specZ) * 180.0 / M_PI;
    } else {
      c.projection = Projection::Orthographic;
      c.eye = glm::dvec3(0.0, 0.0, std::max(specZ, 3.0 * number("radius", 10)));
      c.orthoHeight = 2.0 * halfHeight;
    }
    return c;
  }

  // surf's rotation of the surface: about y first (surf's rot_y turns the other way), then x,
  // then z. (Each axis alone and this order matched surf-alggeo's pictures: tests/surf_test.sh.)
  glm::dmat3 viewRotation() const {
    return surfRotation(2, number("rot_z", 0)) * surfRotation(0, number("rot_x", 0)) *
           surfRotation(1, -number("rot_y", 0));
  }

  std::string_view m_text; // the script, for the line an error shows
  std::vector<Token> m_t;
  std::string m_origin;
  bool m_allowPipe = false;
  std::size_t m_pos = 0;
  int m_depth = 0; // of parentheses, where primary() is
  int m_drawings = 0;
  int m_unary = 0; // unary() calls open
  std::map<std::string, std::size_t> m_labels;
  std::map<std::string, std::string> m_types;
  std::map<std::string, Value> m_values;
  std::optional<SurfImage> m_drawn; // the last drawing, its file not yet named
  std::pair<int, int> m_size{200, 200};
  std::vector<SurfImage> m_images;
};

} // namespace

std::vector<SurfImage> runSurfScript(std::string_view text, const std::string& origin, const std::string& unsavedFile,
                                     bool allowPipe) {
  return Interpreter(text, tokenize(text, origin), origin, allowPipe).run(unsavedFile);
}

} // namespace sc
