// surfcast singular [NAME | FILE | --formula EXPR] [--param ...] [--clip ...] [--json]: the real
// singular points of the scene's first surface inside its clip volume, each proven
// (core/singular_points.h), with its kind and |f| bound, and the boxes the search could not
// settle (curves of singular points, or undecided points), never dropped.
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/scene_options.h"
#include "app/singular_progress.h"
#include "core/number_text.h"
#include "core/singular_scene.h"

#include <glm/geometric.hpp>

#include <cstdio>
#include <string>

namespace sc::app {
namespace {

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
    m_search.progress = singularProgressOnStderr(m_timeout);
    m_search.tape = &compiled.tape;
    SingularReport report;
    try {
      report = singularPointsIn(ex.terms, compiled.bound.degree, scene.clip, m_search);
    } catch (const std::invalid_argument& e) {
      throw UserError{kExitBadInput, std::string("singular points: ") + e.what()};
    }
    endSingularProgress();
    if (m_json) printJson(report);
    else printText(report);
    if (!report.complete)
      throw UserError{kExitStopped, "singular points: stopped by --timeout after " + secondsText(report.seconds) +
                                        " s, so the list is incomplete (" + std::to_string(report.points.size()) +
                                        " points proven so far); give a longer --timeout or a smaller --clip"};
    return kExitOk;
  }

private:
  static void printText(const SingularReport& r) {
    for (const SingularPoint& p : r.points)
      std::printf("%.15g %.15g %.15g %s |f| <= %.3g in a box %.3g wide: a unique critical point of f there\n",
                  p.position.x, p.position.y, p.position.z, singularKindName(p.kind), p.fBound,
                  p.boxHigh.x - p.boxLow.x);
    for (const UndecidedSet& u : r.undecided)
      std::printf("%.15g %.15g %.15g %s (not proven) |f| <= %.3g in a box %.3g wide: %d undecided boxes from %s to %s, "
                  "where the Hessian is %s\n",
                  u.point.x, u.point.y, u.point.z, singularKindName(u.kind), u.fBound, u.high.x - u.low.x, u.boxes,
                  vec(u.low).c_str(), vec(u.high).c_str(),
                  u.kind == SingularKind::Cusp         ? "of rank 2 (a cusp or worse, A_k with k >= 2)"
                  : u.kind == SingularKind::Degenerate ? "of rank 1 or 0 (D4 or worse)"
                                                       : "regular, but the points are too close to separate");
    for (const UndecidedSet& u : r.around)
      std::printf("undecided: %d boxes from %s to %s about the proven point %.15g %.15g %.15g: a second critical point "
                  "there is not excluded\n",
                  u.boxes, vec(u.low).c_str(), vec(u.high).c_str(), u.point.x, u.point.y, u.point.z);
    for (const SingularPoint& p : r.nearSingular)
      std::printf("near %.15g %.15g %.15g: a unique critical point of f in a box %.3g wide, with 0 < |f| <= %.3g there: "
                  "not on the surface (the singular point of a surface close by)\n",
                  p.position.x, p.position.y, p.position.z, p.boxHigh.x - p.boxLow.x, p.fBound);
    for (const UndecidedSet& u : r.curves)
      std::printf("curve: %d boxes from %s to %s (not isolated points)\n", u.boxes, vec(u.low).c_str(), vec(u.high).c_str());
    std::printf("%s; %zu near-singular critical points (%lld boxes, %.2f s)\n", r.summary().c_str(), r.nearSingular.size(),
                r.boxes, r.seconds);
    if (r.total() == 0 && r.curves.empty() && r.complete) std::printf("no real singular point inside the clip volume\n");
  }

  static void printJson(const SingularReport& r) {
    std::printf("{\"points\": [");
    bool first = true;
    const auto point = [&](const glm::dvec3& x, SingularKind kind, double fBound, const glm::dvec3& low,
                           const glm::dvec3& high, bool proven) {
      std::printf("%s{\"x\": %s, \"y\": %s, \"z\": %s, \"kind\": \"%s\", \"f_bound\": %s, \"box\": [%s, %s], "
                  "\"proven\": %s}",
                  first ? "" : ", ", exactDecimal(x.x).c_str(), exactDecimal(x.y).c_str(), exactDecimal(x.z).c_str(),
                  singularKindName(kind), exactDecimal(fBound).c_str(), vec(low).c_str(), vec(high).c_str(),
                  proven ? "true" : "false");
      first = false;
    };
    for (const SingularPoint& p : r.points) point(p.position, p.kind, p.fBound, p.boxLow, p.boxHigh, true);
    for (const UndecidedSet& u : r.undecided) point(u.point, u.kind, u.fBound, u.low, u.high, false);
    std::printf("], \"curves\": [");
    for (std::size_t i = 0; i < r.curves.size(); ++i)
      std::printf("%s{\"boxes\": %d, \"low\": %s, \"high\": %s}", i ? ", " : "", r.curves[i].boxes,
                  vec(r.curves[i].low).c_str(), vec(r.curves[i].high).c_str());
    std::printf("], \"undecided\": %zu, \"near_singular\": %zu, \"complete\": %s}\n", r.undecided.size() + r.around.size(),
                r.nearSingular.size(), r.complete ? "true" : "false");
  }

  SceneOptions m_options;
  SingularOptions m_search;
  bool m_json = false;
  double m_timeout = 0.0; // none
};

} // namespace

std::unique_ptr<Command> makeSingularCommand(CLI::App& parent) { return std::make_unique<SingularCommand>(parent); }

} // namespace sc::app
