#include "support/ray_oracle.h"

#include "core/expr/polynomial.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace sc::test {
namespace {

using Coeffs = std::vector<long double>;

long double choose(int n, int k) {
  long double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// Solves A c = f for the Bernstein coefficients c, A_mi = C(d,i) s_m^i (1-s_m)^(d-i).
Coeffs interpolate(const std::vector<long double>& s, const std::vector<long double>& f, int d) {
  const int n = d + 1;
  std::vector<std::vector<long double>> a(static_cast<std::size_t>(n),
                                          std::vector<long double>(static_cast<std::size_t>(n + 1)));
  for (int m = 0; m < n; ++m) {
    for (int i = 0; i < n; ++i) a[m][i] = choose(d, i) * std::pow(s[m], i) * std::pow(1 - s[m], d - i);
    a[m][n] = f[m];
  }
  for (int col = 0; col < n; ++col) {
    int piv = col;
    for (int r = col + 1; r < n; ++r)
      if (std::fabs(a[r][col]) > std::fabs(a[piv][col])) piv = r;
    std::swap(a[col], a[piv]);
    for (int r = col + 1; r < n; ++r) {
      const long double k = a[r][col] / a[col][col];
      for (int c = col; c <= n; ++c) a[r][c] -= k * a[col][c];
    }
  }
  Coeffs c(static_cast<std::size_t>(n));
  for (int r = n - 1; r >= 0; --r) {
    long double v = a[r][n];
    for (int k = r + 1; k < n; ++k) v -= a[r][k] * c[k];
    c[r] = v / a[r][r];
  }
  return c;
}

long double valueAt(Coeffs c, long double s) {
  for (std::size_t level = 1; level < c.size(); ++level)
    for (std::size_t i = 0; i + level < c.size(); ++i) c[i] = (1 - s) * c[i] + s * c[i + 1];
  return c[0];
}

void halves(const Coeffs& c, Coeffs& left, Coeffs& right) {
  Coeffs b = c;
  const std::size_t n = c.size();
  left.assign(n, 0);
  right.assign(n, 0);
  left[0] = b[0];
  right[n - 1] = b[n - 1];
  for (std::size_t level = 1; level < n; ++level) {
    for (std::size_t i = 0; i + level < n; ++i) b[i] = 0.5L * (b[i] + b[i + 1]);
    left[level] = b[0];
    right[n - 1 - level] = b[n - 1 - level];
  }
}

int signOf(long double v, long double zero) { return v > zero ? 1 : (v < -zero ? -1 : 0); }

struct Isolator {
  long double zero;    // coefficient magnitude treated as zero
  long double tangent; // |value| accepted as a multiple root at the deepest level
  int maxDepth = 44;

  // First root of c on [lo, hi] (c are the coefficients on that interval).
  bool first(const Coeffs& c, long double lo, long double hi, int depth, long double& root) const {
    bool positive = true, negative = true;
    for (long double v : c) {
      positive = positive && v > zero;
      negative = negative && v < -zero;
    }
    if (positive || negative) return false;
    const int s0 = signOf(c.front(), zero), s1 = signOf(c.back(), zero);
    if (s0 == 0) {
      root = lo;
      return true;
    }
    int changes = 0;
    for (std::size_t i = 1; i < c.size(); ++i) changes += signOf(c[i], zero) * signOf(c[i - 1], zero) < 0;
    if (changes == 1 && s0 * s1 < 0) {
      root = bisect(c, lo, hi, s0);
      return true;
    }
    if (depth >= maxDepth) {
      // Multiple-root check: no sign change resolved down to this width; a root only if the
      // polynomial really touches zero here.
      if (std::fabs(valueAt(c, 0.5L)) <= tangent) {
        root = 0.5L * (lo + hi);
        return true;
      }
      return false;
    }
    Coeffs left, right;
    halves(c, left, right);
    const long double mid = 0.5L * (lo + hi);
    return first(left, lo, mid, depth + 1, root) || first(right, mid, hi, depth + 1, root);
  }

  static long double bisect(const Coeffs& c, long double lo, long double hi, int s0) {
    long double a = 0, b = 1;
    for (int i = 0; i < 80; ++i) {
      const long double m = 0.5L * (a + b);
      if (signOf(valueAt(c, m), 0.0L) == s0) a = m;
      else b = m;
    }
    return lo + 0.5L * (a + b) * (hi - lo);
  }
};

} // namespace

RayOracle::RayOracle(const expr::Tree& folded, int degree, const Camera& camera, const ClipVolume& clip, int width,
                     int height)
    : m_formula(folded), m_degree(degree), m_camera(camera), m_clip(clip), m_width(width), m_height(height) {
  m_forward = glm::normalize(camera.target - camera.eye);
  m_right = glm::normalize(glm::cross(m_forward, camera.up));
  m_up = glm::cross(m_right, m_forward);
}

OracleHit RayOracle::trace(int p, int q) const {
  const double u = (p + 0.5) / m_width, v = (q + 0.5) / m_height;
  const double aspect = static_cast<double>(m_width) / m_height;
  glm::dvec3 origin, dir;
  if (m_camera.projection == Projection::Perspective) {
    const double th = std::tan(m_camera.fovYDegrees * M_PI / 360.0);
    origin = m_camera.eye;
    dir = glm::normalize(m_forward + (2 * u - 1) * th * aspect * m_right + (1 - 2 * v) * th * m_up);
  } else {
    const double hh = 0.5 * m_camera.orthoHeight;
    origin = m_camera.eye + (2 * u - 1) * hh * aspect * m_right + (1 - 2 * v) * hh * m_up;
    dir = m_forward;
  }
  // The ray's chord through the clip sphere: |o + t dir - c| = r.
  const glm::dvec3 oc = origin - m_clip.center;
  const double b = glm::dot(oc, dir), c = glm::dot(oc, oc) - m_clip.radius * m_clip.radius;
  const double disc = b * b - c;
  OracleHit hit;
  if (disc < 0) return hit;
  double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
  if (m_camera.projection == Projection::Perspective) t0 = std::max(t0, 0.0);
  if (!(t0 < t1)) return hit;

  const int d = m_degree;
  std::vector<long double> s(static_cast<std::size_t>(d + 1)), f(s.size());
  long double scale = 0;
  for (int m = 0; m <= d; ++m) {
    s[m] = 0.5L * (1 - std::cos((2.0L * m + 1) * M_PI / (2.0L * d + 2)));
    const glm::dvec3 x = origin + (t0 + static_cast<double>(s[m]) * (t1 - t0)) * dir;
    f[m] = expr::evaluateTree(m_formula, x.x, x.y, x.z);
    scale = std::max(scale, std::fabs(f[m]));
  }
  if (scale == 0) return hit;
  const Coeffs coeffs = interpolate(s, f, d);
  Isolator iso{1e-15L * scale, 1e-9L * scale};
  long double root = 0;
  if (!iso.first(coeffs, 0.0L, 1.0L, 0, root)) return hit;
  hit.hit = true;
  hit.t = t0 + static_cast<double>(root) * (t1 - t0);
  hit.position = origin + hit.t * dir;
  return hit;
}

} // namespace sc::test
