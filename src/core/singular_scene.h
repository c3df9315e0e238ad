// The singular points of a scene's surface inside its clip volume: where the search box goes,
// what is kept (inside the volume), and the counts, for every front end (surfcast singular,
// render --singular, the viewer, Python). GL-free.
#pragma once

#include "core/camera.h"
#include "core/singular_points.h"

#include <string>
#include <vector>

namespace sc {

struct SingularReport {
  std::vector<SingularPoint> points;     // proven
  std::vector<UndecidedSet> undecided;   // classified, not proven: each one point
  std::vector<UndecidedSet> around;      // boxes about a proven point: not a point of their own
  std::vector<UndecidedSet> curves;      // non-isolated singular sets
  std::vector<SingularPoint> nearSingular;
  long long boxes = 0;
  double seconds = 0.0;
  bool complete = true; // false: stopped by options.progress

  // By SingularKind (proven and not).
  int count(SingularKind kind) const;
  std::size_t total() const { return points.size() + undecided.size(); }
  // "50 singular points: 50 nodes, 0 isolated, 0 cusps, 0 degenerate; 50 proven, 0 undecided; 0 curves"
  std::string summary() const;
};

// Searches the clip volume's bounding cube, its corner moved off the origin's symmetry planes
// (a point on a halving plane would be split forever), and keeps what lies inside the volume.
// Throws std::invalid_argument as findSingularPoints does.
SingularReport singularPointsIn(const expr::Expansion& f, int degree, const ClipVolume& clip,
                                SingularOptions options = {});

} // namespace sc
