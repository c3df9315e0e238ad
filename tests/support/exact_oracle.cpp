#include "support/exact_oracle.h"

#include <flint/fmpq_poly.h>
#include <flint/fmpz_poly.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

namespace sc::test {
namespace {

// A FLINT value (fmpq, fmpq_poly, fmpz_poly) owned for its scope: v is the T_t a call takes.
template <class T, void (*Init)(T*), void (*Clear)(T*)> struct Owned {
  T v[1];
  Owned() { Init(v); }
  ~Owned() { Clear(v); }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
};
using Rational = Owned<fmpq, fmpq_init, fmpq_clear>;
using RationalPoly = Owned<fmpq_poly_struct, fmpq_poly_init, fmpq_poly_clear>;
using IntegerPoly = Owned<fmpz_poly_struct, fmpz_poly_init, fmpz_poly_clear>;

// A double as the rational it is: m 2^e with m a 53-bit integer.
void setExact(fmpq_t r, double x) {
  if (x == 0.0) {
    fmpq_zero(r);
    return;
  }
  int e = 0;
  const double m = std::frexp(x, &e);
  fmpz_t n;
  fmpz_init(n);
  fmpz_set_si(n, static_cast<slong>(std::ldexp(m, 53)));
  fmpz_set(fmpq_numref(r), n);
  fmpz_one(fmpq_denref(r));
  e -= 53;
  if (e > 0) fmpq_mul_2exp(r, r, static_cast<flint_bitcnt_t>(e));
  else if (e < 0) fmpq_div_2exp(r, r, static_cast<flint_bitcnt_t>(-e));
  fmpz_clear(n);
}

const fmpz* one() {
  static const fmpz value = 1; // an fmpz below 2^62 is the integer itself
  return &value;
}

// x rounded to a multiple of 2^-kGridBits, as a rational.
constexpr int kGridBits = 20;
void setGrid(fmpq_t r, double x) {
  const double n = std::nearbyint(std::ldexp(x, kGridBits));
  fmpq_set_si(r, static_cast<slong>(n), 1);
  fmpq_div_2exp(r, r, kGridBits);
}

// Sign variations of the coefficients (zeros skipped).
int variations(const fmpz_poly_t p) {
  int count = 0, last = 0;
  for (slong k = 0; k <= fmpz_poly_degree(p); ++k) {
    const int s = fmpz_sgn(p->coeffs + k);
    if (s == 0) continue;
    if (last != 0 && s != last) ++count;
    last = s;
  }
  return count;
}

// Descartes' bound for the roots of q in (0, 1): the sign variations of (x+1)^n q(1/(x+1)),
// exact for 0 and 1.
int rootsInUnitBound(const fmpz_poly_t q) {
  IntegerPoly r;
  fmpz_poly_reverse(r.v, q, fmpz_poly_degree(q) + 1);
  fmpz_poly_taylor_shift(r.v, r.v, one());
  return variations(r.v);
}

// 2^n q(x/2) (left half) and 2^n q((x+1)/2) (right half) of q on (0, 1).
void halves(const fmpz_poly_t q, fmpz_poly_t left, fmpz_poly_t right) {
  const slong n = fmpz_poly_degree(q);
  fmpz_poly_set(left, q);
  for (slong k = 0; k <= n; ++k) fmpz_mul_2exp(left->coeffs + k, left->coeffs + k, static_cast<ulong>(n - k));
  fmpz_poly_taylor_shift(right, left, one());
}

// The first root of q in [0, 1) by Vincent–Collins–Akritas bisection on exact integers,
// bisected to width 2^-depth. `multiple`: a part kept more than one variation down to the
// finest width (a multiple root or a cluster narrower than 2^-kMaxDepth).
constexpr int kMaxDepth = 40; // w to ~2.5e-12 of the clip depth range
bool firstInUnit(const fmpz_poly_t q, int depth, fmpz_t index, fmpz_t outIndex, int& outDepth, bool& multiple) {
  if (fmpz_is_zero(q->coeffs)) { // a root at the left end of this part
    fmpz_set(outIndex, index);
    outDepth = depth;
    return true;
  }
  const int v = rootsInUnitBound(q);
  if (v == 0) return false;
  if (depth >= kMaxDepth) {
    multiple = v > 1;
    fmpz_set(outIndex, index);
    outDepth = depth;
    return true;
  }
  IntegerPoly left, right;
  halves(q, left.v, right.v);
  fmpz_t child;
  fmpz_init(child);
  fmpz_mul_2exp(child, index, 1);
  bool found = firstInUnit(left.v, depth + 1, child, outIndex, outDepth, multiple);
  if (!found) {
    fmpz_add_ui(child, child, 1);
    found = firstInUnit(right.v, depth + 1, child, outIndex, outDepth, multiple);
  }
  fmpz_clear(child);
  return found;
}

// q(s) = 2^(24 n) p(a + (b - a) s) on [a, b] = [lo - margin, hi + margin] rounded out to a
// 2^-24 grid (returned in a, b as multiples of 2^-24).
void toUnit(const fmpz_poly_t p, double lo, double hi, fmpz_poly_t q, double& a, double& b) {
  const slong n = fmpz_poly_degree(p);
  const int k = 24;
  a = std::floor(std::ldexp(lo - kClipMargin, k));
  b = std::ceil(std::ldexp(hi + kClipMargin, k));
  fmpz_poly_set(q, p);
  for (slong j = 0; j <= n; ++j) fmpz_mul_2exp(q->coeffs + j, q->coeffs + j, static_cast<ulong>(k * (n - j)));
  fmpz_t c;
  fmpz_init(c);
  fmpz_set_si(c, static_cast<slong>(a));
  fmpz_poly_taylor_shift(q, q, c); // q(x) = P(a + x), P(x) = 2^(kn) p(x / 2^k)
  fmpz_set_si(c, static_cast<slong>(b - a));
  fmpz_t power;
  fmpz_init_set_ui(power, 1);
  for (slong j = 0; j <= n; ++j) { // x = (b - a) s
    fmpz_mul(q->coeffs + j, q->coeffs + j, power);
    fmpz_mul(power, power, c);
  }
  fmpz_clear(power);
  fmpz_clear(c);
}

constexpr int kUnitBits = 24; // toUnit's grid

// The first root of p in [lo, hi] (ExactOracle::trace's rules); p is not zero.
ExactHit firstRootOf(const fmpz_poly_t p, double lo, double hi) {
  ExactHit out;
  const slong n = fmpz_poly_degree(p);
  if (n < 1) return out;
  double a = 0.0, b = 0.0;
  IntegerPoly q;
  toUnit(p, lo, hi, q.v, a, b);
  const int k = kUnitBits;
  fmpz_t index, found;
  fmpz_init(index);
  fmpz_init(found);
  int depth = 0;
  bool multiple = false;
  const bool any = firstInUnit(q.v, 0, index, found, depth, multiple);
  if (any) {
    // w = a' + (b' - a') (found + 1/2) / 2^depth, with a' = a 2^-k, b' = b 2^-k.
    const double s = std::ldexp(fmpz_get_d(found) + 0.5, -depth);
    const double w = std::ldexp(a + (b - a) * s, -k);
    out.w = w;
    if (w < lo + kClipMargin || std::fabs(w - hi) <= kClipMargin || multiple) out.ambiguous = true;
    out.hit = w <= hi + kClipMargin;
    if (w > hi + kClipMargin) out.w = -1.0;
  }
  fmpz_clear(index);
  fmpz_clear(found);
  return out;
}

// The sign of q at s = m / 2^depth, exactly.
int signAt(const fmpz_poly_t q, const fmpz_t m, int depth) {
  Rational s;
  fmpq_set_fmpz_frac(s.v, m, one());
  fmpq_div_2exp(s.v, s.v, static_cast<flint_bitcnt_t>(depth));
  Rational value;
  fmpz_poly_evaluate_fmpq(value.v, q, s.v);
  return fmpq_sgn(value.v);
}

// Every root of q in [0, 1) in order, up to `limit`: VCA bisection until each part holds one
// sign variation (one simple root, with a sign change at its ends), then bisection by exact
// signs to width 2^-kMaxDepth. A part still holding several variations at that width is a
// multiple root or a cluster: one entry, marked multiple. Roots as s in [0, 1).
void allInUnit(const fmpz_poly_t q, const fmpz_poly_t whole, int depth, fmpz_t index, std::size_t limit,
               std::vector<std::pair<double, bool>>& roots) {
  if (roots.size() >= limit) return;
  if (fmpz_is_zero(q->coeffs)) { // a root at this part's left end, of multiplicity m; the rest of q is q / s^m
    slong m = 0;
    while (fmpz_is_zero(q->coeffs + m)) ++m;
    roots.push_back({std::ldexp(fmpz_get_d(index), -depth), m > 1});
    IntegerPoly rest;
    fmpz_poly_shift_right(rest.v, q, m);
    allInUnit(rest.v, whole, depth, index, limit, roots);
    return;
  }
  const int v = rootsInUnitBound(q);
  if (v == 0) return;
  if (v == 1) {
    // One simple root in (m, m + 1) / 2^depth: bisect on `whole`'s exact signs.
    fmpz_t lo, mid;
    fmpz_init_set(lo, index);
    fmpz_init(mid);
    const int sLo = signAt(whole, lo, depth);
    double exact = -1.0;
    int d = depth;
    for (; d < kMaxDepth; ++d) {
      fmpz_mul_2exp(lo, lo, 1);
      fmpz_add_ui(mid, lo, 1);
      const int sMid = signAt(whole, mid, d + 1);
      if (sMid == 0) {
        exact = std::ldexp(fmpz_get_d(mid), -(d + 1));
        break;
      }
      if (sMid == sLo) fmpz_set(lo, mid);
    }
    roots.push_back({exact >= 0.0 ? exact : std::ldexp(fmpz_get_d(lo) + 0.5, -d), false});
    fmpz_clear(lo);
    fmpz_clear(mid);
    return;
  }
  if (depth >= kMaxDepth) {
    roots.push_back({std::ldexp(fmpz_get_d(index) + 0.5, -depth), true});
    return;
  }
  IntegerPoly left, right;
  halves(q, left.v, right.v);
  fmpz_t child;
  fmpz_init(child);
  fmpz_mul_2exp(child, index, 1);
  allInUnit(left.v, whole, depth + 1, child, limit, roots);
  fmpz_add_ui(child, child, 1);
  // The midpoint root, if any, was found as the right half's left end.
  allInUnit(right.v, whole, depth + 1, child, limit, roots);
  fmpz_clear(child);
}

} // namespace

namespace {

// out[q width + p] = trace(p, q) for every pixel, rows taken in turn by one worker a core.
template <class Result, class Trace>
std::vector<Result> everyPixel(int width, int height, const Trace& trace) {
  std::vector<Result> out(static_cast<std::size_t>(width) * height);
  std::atomic<int> next{0};
  const auto worker = [&] {
    for (int q; (q = next.fetch_add(1)) < height;)
      for (int p = 0; p < width; ++p) out[static_cast<std::size_t>(q) * width + p] = trace(p, q);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::max(1u, std::thread::hardware_concurrency()); ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return out;
}

} // namespace

std::vector<ExactHit> ExactOracle::traceImage() const {
  return everyPixel<ExactHit>(m_width, m_height, [this](int p, int q) { return trace(p, q); });
}

std::vector<ExactCrossings> ExactOracle::traceAllImage(std::size_t limit) const {
  return everyPixel<ExactCrossings>(m_width, m_height, [this, limit](int p, int q) { return traceAll(p, q, limit); });
}

ExactOracle::ExactOracle(const expr::Tree& folded, const FrustumMap& map, int width, int height, RayEnds ends)
    : m_formula(folded), m_map(map), m_width(width), m_height(height), m_ends(ends) {}

namespace {

// f(a + w (b - a)) as an exact rational polynomial in w, from the folded tree (children before
// parents); a and b as the exact rationals given by `set`.
void rayPolynomial(const expr::Tree& formula, const glm::dvec3& a, const glm::dvec3& b, void (*set)(fmpq_t, double),
                   fmpq_poly_t result) {
  const std::vector<expr::Node>& nodes = formula.nodes;
  std::vector<RationalPoly> value(nodes.size());
  Rational c0, c1;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const expr::Node& nd = nodes[i];
    fmpq_poly_struct* out = value[i].v;
    const auto operand = [&](std::int32_t k) { return value[static_cast<std::size_t>(k)].v; };
    switch (nd.kind) {
    case expr::NodeKind::Number:
      setExact(c0.v, nd.value);
      fmpq_poly_set_fmpq(out, c0.v);
      break;
    case expr::NodeKind::Variable:
      set(c0.v, a[nd.variable]);
      set(c1.v, b[nd.variable]);
      fmpq_sub(c1.v, c1.v, c0.v); // x(w) = a + (b - a) w
      fmpq_poly_zero(out);
      fmpq_poly_set_coeff_fmpq(out, 0, c0.v);
      fmpq_poly_set_coeff_fmpq(out, 1, c1.v);
      break;
    case expr::NodeKind::Negate: fmpq_poly_neg(out, operand(nd.lhs)); break;
    case expr::NodeKind::Add: fmpq_poly_add(out, operand(nd.lhs), operand(nd.rhs)); break;
    case expr::NodeKind::Sub: fmpq_poly_sub(out, operand(nd.lhs), operand(nd.rhs)); break;
    case expr::NodeKind::Mul: fmpq_poly_mul(out, operand(nd.lhs), operand(nd.rhs)); break;
    case expr::NodeKind::Div:
      setExact(c0.v, nodes[static_cast<std::size_t>(nd.rhs)].value);
      fmpq_poly_scalar_div_fmpq(out, operand(nd.lhs), c0.v);
      break;
    case expr::NodeKind::Pow:
      fmpq_poly_pow(out, operand(nd.lhs), static_cast<ulong>(nodes[static_cast<std::size_t>(nd.rhs)].value));
      break;
    default: throw std::invalid_argument("ExactOracle: not a folded polynomial tree");
    }
  }
  fmpq_poly_set(result, value[static_cast<std::size_t>(formula.root)].v);
}

} // namespace

ExactHit ExactOracle::trace(int p, int q) const {
  const double u = (p + 0.5) / m_width, v = (q + 0.5) / m_height;
  const Interval clip = m_map.clipInterval(u, v);
  if (clip.empty()) return {};
  const glm::dvec3 a = m_map.worldFromFrustum(u, v, 0.0), b = m_map.worldFromFrustum(u, v, 1.0);
  RationalPoly ray;
  rayPolynomial(m_formula, a, b, m_ends == RayEnds::Grid ? setGrid : setExact, ray.v);
  IntegerPoly numerator;
  fmpq_poly_get_numerator(numerator.v, ray.v);
  if (fmpz_poly_is_zero(numerator.v)) return {true, false, -1.0}; // the ray lies in the surface
  return firstRootOf(numerator.v, clip.lo, clip.hi);
}

double ExactOracle::bernsteinDistance(const expr::Tree& folded, const glm::dvec3& a, const glm::dvec3& b,
                                      const std::vector<DoubleDouble>& coefficients) {
  RationalPoly ray;
  rayPolynomial(folded, a, b, setExact, ray.v);
  const slong m = static_cast<slong>(coefficients.size()) - 1;
  if (fmpq_poly_degree(ray.v) > m) return INFINITY;
  // c_k = Σ_{i <= k} C(k, i) / C(m, i) a_i for p(s) = Σ a_i s^i (monomial to Bernstein).
  Rational ai, term, ck, got, diff, weight;
  double worst = 0.0;
  for (slong k = 0; k <= m; ++k) {
    fmpq_zero(ck.v);
    for (slong i = 0; i <= k; ++i) {
      fmpq_poly_get_coeff_fmpq(ai.v, ray.v, i);
      fmpz_bin_uiui(fmpq_numref(weight.v), static_cast<ulong>(k), static_cast<ulong>(i));
      fmpz_bin_uiui(fmpq_denref(weight.v), static_cast<ulong>(m), static_cast<ulong>(i));
      fmpq_canonicalise(weight.v);
      fmpq_mul(term.v, ai.v, weight.v);
      fmpq_add(ck.v, ck.v, term.v);
    }
    const DoubleDouble& c = coefficients[static_cast<std::size_t>(k)];
    setExact(got.v, c.hi);
    setExact(term.v, c.lo);
    fmpq_add(got.v, got.v, term.v);
    fmpq_sub(diff.v, got.v, ck.v);
    fmpq_abs(diff.v, diff.v);
    worst = std::max(worst, fmpq_get_d(diff.v)); // rounded: a test's measure, not a bound
  }
  return worst;
}

ExactCrossings ExactOracle::traceAll(int p, int q, std::size_t limit) const {
  ExactCrossings out;
  const double u = (p + 0.5) / m_width, v = (q + 0.5) / m_height;
  const Interval clip = m_map.clipInterval(u, v);
  if (clip.empty()) return out;
  const glm::dvec3 a = m_map.worldFromFrustum(u, v, 0.0), b = m_map.worldFromFrustum(u, v, 1.0);
  RationalPoly ray;
  rayPolynomial(m_formula, a, b, m_ends == RayEnds::Grid ? setGrid : setExact, ray.v);
  IntegerPoly numerator;
  fmpq_poly_get_numerator(numerator.v, ray.v);
  if (fmpz_poly_is_zero(numerator.v)) {
    out.ambiguous = true; // the ray lies in the surface
    return out;
  }
  return allRootsOf(numerator.v, clip.lo, clip.hi, limit);
}

ExactCrossings ExactOracle::allRootsOf(const fmpz_poly_struct* p, double lo, double hi, std::size_t limit) {
  ExactCrossings out;
  if (fmpz_poly_degree(p) < 1) return out;
  double a = 0.0, b = 0.0;
  IntegerPoly q;
  toUnit(p, lo, hi, q.v, a, b);
  std::vector<std::pair<double, bool>> roots;
  fmpz_t index;
  fmpz_init(index);
  allInUnit(q.v, q.v, 0, index, limit + 1, roots); // one more: is the last one within the margin of hi?
  fmpz_clear(index);
  double last = -1.0;
  for (const auto& [s, multiple] : roots) {
    const double w = std::ldexp(a + (b - a) * s, -kUnitBits);
    if (w > hi + kClipMargin) break;
    if (w < lo + kClipMargin || std::fabs(w - hi) <= kClipMargin || multiple) out.ambiguous = true;
    if (last >= 0.0 && w - last < kCrossingSeparation) out.ambiguous = true;
    if (w < lo - kClipMargin) continue;
    last = w;
    if (out.w.size() < limit) out.w.push_back(w);
  }
  return out;
}

std::vector<std::pair<double, bool>> ExactOracle::bernsteinRoots(const std::vector<double>& c, double lo, double hi) {
  const slong d = static_cast<slong>(c.size()) - 1;
  // p(t) = Σ c_k C(d, k) t^k (1 − t)^(d − k), exactly.
  RationalPoly p, term, oneMinus, power;
  fmpq_poly_zero(p.v);
  fmpq_poly_set_coeff_si(oneMinus.v, 0, 1);
  fmpq_poly_set_coeff_si(oneMinus.v, 1, -1);
  Rational ck;
  fmpz_t binomial;
  fmpz_init(binomial);
  for (slong k = 0; k <= d; ++k) {
    fmpq_poly_pow(power.v, oneMinus.v, static_cast<ulong>(d - k));
    fmpq_poly_shift_left(term.v, power.v, k);
    setExact(ck.v, c[static_cast<std::size_t>(k)]);
    fmpz_bin_uiui(binomial, static_cast<ulong>(d), static_cast<ulong>(k));
    fmpq_mul_fmpz(ck.v, ck.v, binomial);
    fmpq_poly_scalar_mul_fmpq(term.v, term.v, ck.v);
    fmpq_poly_add(p.v, p.v, term.v);
  }
  fmpz_clear(binomial);
  IntegerPoly numerator;
  fmpq_poly_get_numerator(numerator.v, p.v);
  if (fmpz_poly_is_zero(numerator.v)) return {{lo, true}};
  std::vector<std::pair<double, bool>> roots;
  if (fmpz_poly_degree(numerator.v) < 1) return roots;
  double a = 0.0, b = 0.0;
  IntegerPoly q;
  toUnit(numerator.v, lo, hi, q.v, a, b);
  fmpz_t index;
  fmpz_init(index);
  allInUnit(q.v, q.v, 0, index, static_cast<std::size_t>(d) + 1, roots);
  fmpz_clear(index);
  for (auto& [s, multiple] : roots) s = std::ldexp(a + (b - a) * s, -kUnitBits);
  return roots;
}

ExactCrossings ExactOracle::allRootsOfProduct(const std::vector<std::pair<long, long>>& roots, double lo, double hi,
                                              std::size_t limit) {
  IntegerPoly p, factor;
  fmpz_poly_one(p.v);
  for (const auto& [num, den] : roots) {
    fmpz_poly_zero(factor.v);
    fmpz_poly_set_coeff_si(factor.v, 0, -num);
    fmpz_poly_set_coeff_si(factor.v, 1, den);
    fmpz_poly_mul(p.v, p.v, factor.v);
  }
  return allRootsOf(p.v, lo, hi, limit);
}

ExactHit ExactOracle::firstRootOfProduct(const std::vector<std::pair<long, long>>& roots, double lo, double hi) {
  IntegerPoly p, factor;
  fmpz_poly_set_si(p.v, 1);
  for (const auto& [num, den] : roots) {
    fmpz_poly_zero(factor.v);
    fmpz_poly_set_coeff_si(factor.v, 0, -num);
    fmpz_poly_set_coeff_si(factor.v, 1, den);
    fmpz_poly_mul(p.v, p.v, factor.v);
  }
  return firstRootOf(p.v, lo, hi);
}

} // namespace sc::test
