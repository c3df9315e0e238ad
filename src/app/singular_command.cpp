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
    const auto start = std::chrono::steady_clock::now();
    SingularSearch found;
    try {
      found = findSingularPoints(ex.terms, compiled.bound.degree, low, high, m_search);
    } catch (const std::invalid_argument& e) {
      throw UserError{kExitBadInput, std::string("singular points: ") + e.what()};
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::vector<SingularPoint> points;
    for (const SingularPoint& p : found.points)
      if (inside(clip, p.position)) points.push_back(p);
    std::vector<SingularPoint> near;
    for (const SingularPoint& p : found.nearSingular)
      if (inside(clip, p.position)) near.push_back(p);
    std::vector<UndecidedSet> curves, undecided;
    for (const UndecidedSet& u : found.undecided) (u.curve ? curves : undecided).push_back(u);
    if (m_json) printJson(points, near, curves, undecided);
    else printText(points, near, curves, undecided, found.boxes, seconds);
    return kExitOk;
  }

private:
  static void printText(const std::vector<SingularPoint>& points, const std::vector<SingularPoint>& near,
                        const std::vector<UndecidedSet>& curves, const std::vector<UndecidedSet>& undecided,
                        long long boxes, double seconds) {
    int nodes = 0, isolated = 0;
    for (const SingularPoint& p : points) {
      (p.kind == SingularKind::Node ? nodes : isolated) += 1;
      std::printf("%.15g %.15g %.15g %s |f| <= %.3g in a box %.3g wide: a unique critical point of f there\n",
                  p.position.x, p.position.y, p.position.z, singularKindName(p.kind), p.fBound,
                  p.boxHigh.x - p.boxLow.x);
    }
    for (const SingularPoint& p : near)
      std::printf("near %.15g %.15g %.15g: a unique critical point of f in a box %.3g wide, with 0 < |f| <= %.3g there: "
                  "not on the surface (the singular point of a surface close by)\n",
                  p.position.x, p.position.y, p.position.z, p.boxHigh.x - p.boxLow.x, p.fBound);
    for (const UndecidedSet& u : curves)
      std::printf("curve: %d boxes from %s to %s (not isolated points)\n", u.boxes, vec(u.low).c_str(), vec(u.high).c_str());
    for (const UndecidedSet& u : undecided)
      std::printf("undecided: %d boxes from %s to %s (a degenerate point, or points too close to separate)\n", u.boxes,
                  vec(u.low).c_str(), vec(u.high).c_str());
    std::printf("%zu singular points: %d nodes, %d isolated; %zu curves; %zu undecided; %zu near-singular critical points "
                "(%lld boxes, %.2f s)\n",
                points.size(), nodes, isolated, curves.size(), undecided.size(), near.size(), boxes, seconds);
  }

  static void printJson(const std::vector<SingularPoint>& points, const std::vector<SingularPoint>& near,
                        const std::vector<UndecidedSet>& curves, const std::vector<UndecidedSet>& undecided) {
    std::printf("{\"points\": [");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const SingularPoint& p = points[i];
      std::printf("%s{\"x\": %s, \"y\": %s, \"z\": %s, \"kind\": \"%s\", \"f_bound\": %s, \"box\": [%s, %s]}",
                  i ? ", " : "", exactDecimal(p.position.x).c_str(), exactDecimal(p.position.y).c_str(),
                  exactDecimal(p.position.z).c_str(), singularKindName(p.kind), exactDecimal(p.fBound).c_str(),
                  vec(p.boxLow).c_str(), vec(p.boxHigh).c_str());
    }
    std::printf("], \"curves\": [");
    for (std::size_t i = 0; i < curves.size(); ++i)
      std::printf("%s{\"boxes\": %d, \"low\": %s, \"high\": %s}", i ? ", " : "", curves[i].boxes,
                  vec(curves[i].low).c_str(), vec(curves[i].high).c_str());
    std::printf("], \"undecided\": %zu, \"near_singular\": %zu}\n", undecided.size(), near.size());
  }

  SceneOptions m_options;
  SingularOptions m_search;
  bool m_json = false;
};

} // namespace

std::unique_ptr<Command> makeSingularCommand(CLI::App& parent) { return std::make_unique<SingularCommand>(parent); }

} // namespace sc::app
