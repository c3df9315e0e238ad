// The real singular points of a surface f = 0 in a box: the common zeros of f, f_x, f_y, f_z,
// found by a certified subdivision and proven one by one (issue 40; GL-free).
//
// The search: f and its gradient in tensor Bernstein form over the box (exact conversion of the
// expanded polynomial, with an error bound that every step carries); a box is dropped only where
// one of the four certainly has one sign on it (its coefficients beyond their error bound). A
// box that is kept is tested by Krawczyk's operator for the gradient G = ∇f with the Hessian's
// enclosure H(X) from the gradient's coefficients: K(X) = m - Y G(m) + (I - Y H(X))(X - m),
// Y ~ H(m)^-1. K(X) inside X proves exactly one zero of G in X (and H regular on X, so the
// point's Hessian has rank 3); K(X) disjoint from X proves none. Otherwise the box is halved in
// each axis, down to a least width; the boxes left there are reported, never dropped: grouped
// into connected sets, a long set is a curve of singular points (or of critical points the
// search could not separate), a short one an undecided point (a cusp or worse has a singular
// Hessian, which Krawczyk cannot prove).
//
// Two more steps make the search fast at high degree (Sarti's dodecic: 440 nodes in its clip
// ball). A box is also dropped where the gradient's component along its direction at the box's
// centre certainly keeps a sign (singular_tensor.h). And in boxes an eighth of the search box wide
// and smaller, Newton's method from a kept box's centre gives a point p, and Krawczyk is tried on cubes
// centred on p (where it needs only ||I - Y H(X)|| < 1): a cube proven to hold one critical point
// settles every box inside it. The tensors' error bound, inherited from the root box (where f is
// as large as at its far corners), is renewed from the monomials where it outgrows 1e-6 of the
// coefficients.
//
// A proven point is refined by Newton's method and proven again within 1e-12 of the clip radius
// where the coefficients' rounding allows it (else 1e-10, 1e-8); |f| over the final box is
// bounded by interval arithmetic on the monomials. The kind comes from the Hessian's signature
// there (constant over the box, as H(X) is regular): a node (a real cone, signature (2,1)) or an
// isolated real point ((3,0)). Undecided sets are classified by the Hessian's rank at their
// point (cusps and worse: UndecidedSet).
#pragma once

#include "core/expr/expand.h"
#include "core/expr/tape.h"

#include <glm/vec3.hpp>

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace sc {

// From the Hessian at the point: rank 3 with signature (2,1) a node (a real cone), (3,0) an
// isolated real point; rank 2 a cusp or worse (A_k, k >= 2); rank <= 1 degenerate (D4 and up).
enum class SingularKind { Node, Isolated, Cusp, Degenerate };
const char* singularKindName(SingularKind kind); // "node", "isolated", "cusp", "degenerate"

struct SingularPoint {
  glm::dvec3 position{0.0};
  glm::dvec3 boxLow{0.0}, boxHigh{0.0}; // the box that proves it: one critical point of f in it
  double fBound = 0.0;                   // |f| <= fBound on that box
  SingularKind kind = SingularKind::Node;
  bool onSurface = true; // false: f certainly is not 0 on the box (SingularSearch::nearSingular)
};

// Boxes of the least width that neither test settled, connected (sharing a face, edge or corner).
struct UndecidedSet {
  glm::dvec3 low{0.0}, high{0.0}; // their bounding box
  int boxes = 0;
  bool curve = false; // longer than 16 least widths: a curve of singular points, not a point
  std::vector<glm::dvec3> centres; // a curve's: its least boxes' centres (to draw it)
  // A set that is not a curve, classified: the point of least |∇f| in it, the Hessian's kind
  // there (a cusp has rank 2, which is why Krawczyk cannot prove it) and |f| <= fBound over
  // all of the set's box. Not proven: a singular Hessian admits no uniqueness test, and a
  // degenerate critical point splits under any rounding of f (into two close ones, or none).
  glm::dvec3 point{0.0};
  SingularKind kind = SingularKind::Cusp;
  double fBound = 0.0;
  // Its point is one already proven (and listed) in a box that does not hold all of the set:
  // the boxes left are where the search could not exclude a second one, not a point of their own.
  bool atProvenPoint = false;
};

struct SingularSearch {
  std::vector<SingularPoint> points;
  // Proven critical points of f where f is not 0 but within 1e-6 of its terms' size: the
  // singular points of a surface close by, e.g. a formula whose constants are rounded
  // (realsurf's Kummer surface writes sqrt(3) as 1.7320508). Not singular points of this one.
  std::vector<SingularPoint> nearSingular;
  std::vector<UndecidedSet> undecided;
  // The boxes each proven to hold exactly one critical point of f (the one listed): an
  // undecided set inside one of them is settled.
  std::vector<std::array<glm::dvec3, 2>> proven;
  long long boxes = 0; // examined
};

// Where a search stands, for progress and for stopping it (SingularOptions::progress).
struct SingularProgress {
  long long boxes = 0; // examined so far (the outer search and the sets searched again)
  std::size_t points = 0;
};

struct SingularOptions {
  int leastDepth = 12;        // halvings of the box, at most (the least width: its 1/4096)
  long long maxBoxes = 20000000;
  bool refineSets = true; // search the sets of least boxes again, each as one box (findSingularPoints)
  // Only the points inside this ball are wanted (radius 0: all of the box): a box wholly
  // outside it is dropped.
  glm::dvec3 ballCenter{0.0};
  double ballRadius = 0.0;
  // Called at every box; returning false stops the search: findSingularPoints then throws
  // SingularSearchStopped, with what it had found.
  std::function<bool(const SingularProgress&)> progress;
  // The formula as written (or none): the final proofs take ∇f at their box's midpoint from it in
  // certified double-double, narrower than the expanded polynomial's rounding (a point proven
  // within 1e-12 of the clip radius where that rounding allowed only 1e-10).
  const expr::Tape* tape = nullptr;
  long long boxesBefore = 0; // what the outer search had counted (for the inner ones' progress)
  std::size_t pointsBefore = 0;
};

struct SingularSearchStopped {
  SingularSearch found; // so far: incomplete
};

// The singular points of the polynomial in the axis-aligned box [low, high]. Throws
// std::invalid_argument for a polynomial of degree < 2 or over 40, SingularSearchStopped where
// options.progress stops it.
SingularSearch findSingularPoints(const expr::Expansion& f, int degree, const glm::dvec3& low, const glm::dvec3& high,
                                  const SingularOptions& options = {});

} // namespace sc
