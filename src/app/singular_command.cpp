// surfcast singular [NAME | FILE | --formula EXPR] [--param ...] [--clip ...] [--json]: the real
// singular points of the scene's first surface inside its clip volume, each proven
// (core/singular_points.h), with its kind and |f| bound, and the boxes the search could not
// settle (curves of singular points, or undecided points), never dropped.
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/scene_options.h"
#include "core/number_text.h"
#include "core/singular_points.h"

#include <glm/geometric.hpp>

#include <chrono>
#include <cstdio>
#include <string>

#include <unistd.h>

namespace sc::app {
namespace {

// Inside the clip volume (the search box holds it).
bool inside(const ClipVolume& clip, const glm::dvec3& p) {
  switch (clip.shape) {
  case ClipShape::Sphere: return glm::length(p - clip.center) <= clip.radius;
  case ClipShape::Box: return glm::all(glm::lessThanEqual(glm::abs(p - clip.center), clip.halfExtent));
  case ClipShape::None: return glm::length(p - clip.center) <= clip.radius;
  }
  return false;
}

std::string vec(const glm::dvec3& v) {
  return "[" + exactDecimal(v.x) + ", " + exactDecimal(v.y) + ", " + exactDecimal(v.z) + "]";
}

std::string secondsText(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", s);
  return text;
}

class SingularCommand : public Command {
public:
  explicit SingularCommand(CLI::App& parent) {
    m_sub = parent.add_subcommand("singular", "List the real singular points inside the clip volume, each proven "
                                              "(a unique critical point of f in its box, |f| bounded), with its kind");
    m_options.addTo(*m_sub);
    m_sub->add_flag("--json", m_json, "Print one JSON object: points, curves, undecided");
    m_sub->add_option("--depth", m_search.leastDepth, "Halvings of the search box at most (its least width)")
        ->check(CLI::Range(4, 24))
        ->capture_default_str();
    m_sub->add_option("--timeout", m_timeout, "Stop the search after this many seconds (exit 6: the list is incomplete)")
        ->check(CLI::PositiveNumber);
  }

  int run() override {
    const Scene scene = m_options.resolve();
    const CompiledScene compiled = compileScene(scene, false, expr::kBatchExpansionBudget);
    const expr::ExpansionResult ex = expr::expandDegree(compiled.bound.folded, expr::kBatchExpansionBudget);
    if (!ex.complete) throw UserError{kExitBadInput, "the formula is too large to expand for the singular points' search"};
    if (compiled.bound.degree < 2) throw UserError{kExitBadInput, "a surface of degree 1 has no singular points"};
    // The search box: the clip volume's bounding cube, its corner moved off the origin's
    // symmetry planes (a point on a halving plane would be split forever).
    const ClipVolume& clip = scene.clip;
    const glm::dvec3 half = clip.shape == ClipShape::Box ? clip.halfExtent : glm::dvec3(clip.radius);
    const glm::dvec3 low = clip.center - half * 1.0123, high = clip.center + half * 1.0371;
    if (clip.shape != ClipShape::Box) {
      m_search.ballCenter = clip.center;
      m_search.ballRadius = clip.radius;
    }
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    double reported = 0.0;
    m_search.progress = [&](const SingularProgress& at) {
      const double t = elapsed();
      if (t >= reported + 1.0) { // after the first second, once a second
        reported = t;
        std::fprintf(stderr, "%ssingular points: %lld boxes, %zu points so far, %.0f s", m_tty ? "\r" : "", at.boxes,
                     at.points, t);
        std::fputs(m_tty ? "" : "\n", stderr);
      }
      return m_timeout <= 0.0 || t < m_timeout;
    };
    SingularSearch found;
    bool stopped = false;
    try {
      found = findSingularPoints(ex.terms, compiled.bound.degree, low, high, m_search);
    } catch (const std::invalid_argument& e) {
      throw UserError{kExitBadInput, std::string("singular points: ") + e.what()};
    } catch (SingularSearchStopped& s) {
      found = std::move(s.found);
      stopped = true;
    }
    if (m_tty && reported > 0.0) std::fputs("\n", stderr);
    const double seconds = elapsed();
    std::vector<SingularPoint> points;
    for (const SingularPoint& p : found.points)
      if (inside(clip, p.position)) points.push_back(p);
    std::vector<SingularPoint> near;
    for (const SingularPoint& p : found.nearSingular)
      if (inside(clip, p.position)) near.push_back(p);
    std::vector<UndecidedSet> curves, undecided;
    std::vector<UndecidedSet> around; // boxes about a proven point, not a point of their own
    for (const UndecidedSet& u : found.undecided)
      if (u.curve) curves.push_back(u);
      else if (inside(clip, u.point)) (u.atProvenPoint ? around : undecided).push_back(u);
    if (m_json) printJson(points, near, curves, undecided, around.size(), stopped);
    else printText(points, near, curves, undecided, around, found.boxes, seconds, stopped);
    if (stopped)
      throw UserError{kExitStopped, "singular points: stopped by --timeout after " + secondsText(seconds) +
                                        " s, so the list is incomplete (" + std::to_string(points.size()) +
                                        " points proven so far); give a longer --timeout or a smaller --clip"};
    return kExitOk;
  }

private:
  static void printText(const std::vector<SingularPoint>& points, const std::vector<SingularPoint>& near,
                        const std::vector<UndecidedSet>& curves, const std::vector<UndecidedSet>& undecided,
                        const std::vector<UndecidedSet>& around, long long boxes, double seconds, bool stopped) {
    int count[4] = {0, 0, 0, 0}; // by SingularKind
    for (const SingularPoint& p : points) {
      ++count[static_cast<int>(p.kind)];
      std::printf("%.15g %.15g %.15g %s |f| <= %.3g in a box %.3g wide: a unique critical point of f there\n",
                  p.position.x, p.position.y, p.position.z, singularKindName(p.kind), p.fBound,
                  p.boxHigh.x - p.boxLow.x);
    }
    for (const UndecidedSet& u : undecided) {
      ++count[static_cast<int>(u.kind)];
      std::printf("%.15g %.15g %.15g %s (not proven) |f| <= %.3g in a box %.3g wide: %d undecided boxes from %s to %s, "
                  "where the Hessian is %s\n",
                  u.point.x, u.point.y, u.point.z, singularKindName(u.kind), u.fBound, u.high.x - u.low.x, u.boxes,
                  vec(u.low).c_str(), vec(u.high).c_str(),
                  u.kind == SingularKind::Cusp         ? "of rank 2 (a cusp or worse, A_k with k >= 2)"
                  : u.kind == SingularKind::Degenerate ? "of rank 1 or 0 (D4 or worse)"
                                                       : "regular, but the points are too close to separate");
    }
    for (const UndecidedSet& u : around)
      std::printf("undecided: %d boxes from %s to %s about the proven point %.15g %.15g %.15g: a second critical point "
                  "there is not excluded\n",
                  u.boxes, vec(u.low).c_str(), vec(u.high).c_str(), u.point.x, u.point.y, u.point.z);
    for (const SingularPoint& p : near)
      std::printf("near %.15g %.15g %.15g: a unique critical point of f in a box %.3g wide, with 0 < |f| <= %.3g there: "
                  "not on the surface (the singular point of a surface close by)\n",
                  p.position.x, p.position.y, p.position.z, p.boxHigh.x - p.boxLow.x, p.fBound);
    for (const UndecidedSet& u : curves)
      std::printf("curve: %d boxes from %s to %s (not isolated points)\n", u.boxes, vec(u.low).c_str(), vec(u.high).c_str());
    std::printf("%zu singular points: %d nodes, %d isolated, %d cusps, %d degenerate; %zu proven, %zu undecided; "
                "%zu curves; %zu near-singular critical points (%lld boxes, %.2f s)\n",
                points.size() + undecided.size(), count[0], count[1], count[2], count[3], points.size(),
                undecided.size() + around.size(), curves.size(), near.size(), boxes, seconds);
    if (points.empty() && undecided.empty() && curves.empty() && !stopped)
      std::printf("no real singular point inside the clip volume\n");
  }

  static void printJson(const std::vector<SingularPoint>& points, const std::vector<SingularPoint>& near,
                        const std::vector<UndecidedSet>& curves, const std::vector<UndecidedSet>& undecided,
                        std::size_t around, bool stopped) {
    std::printf("{\"points\": [");
    const auto point = [](bool first, const glm::dvec3& x, SingularKind kind, double fBound, const glm::dvec3& low,
                          const glm::dvec3& high, bool proven) {
      std::printf("%s{\"x\": %s, \"y\": %s, \"z\": %s, \"kind\": \"%s\", \"f_bound\": %s, \"box\": [%s, %s], "
                  "\"proven\": %s}",
                  first ? "" : ", ", exactDecimal(x.x).c_str(), exactDecimal(x.y).c_str(), exactDecimal(x.z).c_str(),
                  singularKindName(kind), exactDecimal(fBound).c_str(), vec(low).c_str(), vec(high).c_str(),
                  proven ? "true" : "false");
    };
    for (std::size_t i = 0; i < points.size(); ++i)
      point(i == 0, points[i].position, points[i].kind, points[i].fBound, points[i].boxLow, points[i].boxHigh, true);
    for (std::size_t i = 0; i < undecided.size(); ++i)
      point(i == 0 && points.empty(), undecided[i].point, undecided[i].kind, undecided[i].fBound, undecided[i].low,
            undecided[i].high, false);
    std::printf("], \"curves\": [");
    for (std::size_t i = 0; i < curves.size(); ++i)
      std::printf("%s{\"boxes\": %d, \"low\": %s, \"high\": %s}", i ? ", " : "", curves[i].boxes,
                  vec(curves[i].low).c_str(), vec(curves[i].high).c_str());
    std::printf("], \"undecided\": %zu, \"near_singular\": %zu, \"complete\": %s}\n", undecided.size() + around,
                near.size(), stopped ? "false" : "true");
  }

  SceneOptions m_options;
  SingularOptions m_search;
  bool m_json = false;
  double m_timeout = 0.0; // none
  bool m_tty = isatty(2) != 0;
};

} // namespace

std::unique_ptr<Command> makeSingularCommand(CLI::App& parent) { return std::make_unique<SingularCommand>(parent); }

} // namespace sc::app
