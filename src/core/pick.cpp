#include "core/pick.h"

#include "core/certified_root.h"
#include "core/frustum_form.h"
#include "core/ray_polynomial.h"

namespace sc {

std::optional<glm::dvec3> surfacePointAt(const expr::Tape& formula, const FrustumMap& map, double u, double v) {
  const Interval clip = map.clipInterval(u, v);
  if (clip.empty() || !(clip.hi > clip.lo)) return std::nullopt;
  RayPolynomialBuilder builder(formula);
  const RayPolynomial r =
      builder.build(extendedFrustumPoint(map, u, v, clip.lo), extendedFrustumPoint(map, u, v, clip.hi));
  if (r.degree < 0) return std::nullopt;
  // Widths on s in [0, 1] over the clip interval: far below a pixel at 1e-7 of the clip radius.
  const CertifiedRoot root = certifiedFirstRoot(r.c.data(), r.degree, 0.0, 1.0, r.bound, {1e-13, 1e-12, 400});
  if (!root.found) return std::nullopt;
  return map.worldFromFrustum(u, v, clip.lo + root.w * (clip.hi - clip.lo));
}

} // namespace sc
