// surfcast bench --singular NAMES: the singular points' search (core/singular_scene.h) on gallery
// surfaces, its counts and its wall time (min and median of --repeat runs), one row each.
#include "app/bench_singular.h"

#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/scene_options.h"
#include "core/singular_scene.h"

#include <algorithm>
#include <cstdio>
#include <thread>

namespace sc::app {

// The record surfaces the issue names, in its order.
const std::vector<std::string>& singularBenchRecords() {
  static const std::vector<std::string> names{"barth-sextic",  "endrass-octic",  "labs-septic", "sarti-dodecic",
                                              "togliatti-quintic", "kummer-quartic", "cayley-cubic"};
  return names;
}

int runSingularBench(std::vector<std::string> names, int repeat) {
  if (names.size() == 1 && names[0] == "records") names = singularBenchRecords();
  std::vector<Scene> scenes;
  for (const std::string& name : names) scenes.push_back(loadGallerySurface(name)); // every name checked first
  std::printf("# surfcast bench --singular: the certified search in each clip volume, %u hardware threads (the "
              "search uses one); wall seconds, min and median of %d\n",
              std::max(1u, std::thread::hardware_concurrency()), repeat);
  std::printf("%-22s %4s %6s %6s %6s %6s %6s %6s %6s %9s %9s %9s\n", "surface", "deg", "nodes", "isol", "cusps", "degen",
              "proven", "undec", "curves", "boxes", "min s", "median s");
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const CompiledScene c = compileScene(scenes[i], false, expr::kBatchExpansionBudget);
    const expr::ExpansionResult ex = expr::expandDegree(c.bound.folded, expr::kBatchExpansionBudget);
    if (!ex.complete || c.bound.degree < 2) {
      std::printf("%-22s %4d (not searched: %s)\n", names[i].c_str(), c.bound.degree,
                  c.bound.degree < 2 ? "degree 1" : "too large to expand");
      continue;
    }
    std::vector<double> seconds;
    SingularReport r;
    SingularOptions options;
    options.tape = &c.tape;
    for (int k = 0; k < repeat; ++k) {
      r = singularPointsIn(ex.terms, c.bound.degree, scenes[i].clip, options);
      seconds.push_back(r.seconds);
    }
    std::sort(seconds.begin(), seconds.end());
    std::printf("%-22s %4d %6d %6d %6d %6d %6zu %6zu %6zu %9lld %9.3f %9.3f\n", names[i].c_str(), c.bound.degree,
                r.count(SingularKind::Node), r.count(SingularKind::Isolated), r.count(SingularKind::Cusp),
                r.count(SingularKind::Degenerate), r.points.size(), r.undecided.size() + r.around.size(), r.curves.size(),
                r.boxes, seconds.front(), seconds[seconds.size() / 2]);
    std::fflush(stdout);
  }
  return kExitOk;
}

} // namespace sc::app
