// The contractions around the lockstep finder (batch_root.h), per Highway target as the finder
// is (batch_root.cpp): a row's rays from the frustum form, and a hit's ∂g/∂u and ∂g/∂v
// coefficients, each lane summing in the order of the scalar loop it replaces (cpu_trace.cpp).
#include "render/cpu/batch_root.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/cpu/batch_contract.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace sc::cpu::HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;

int lanes() { return static_cast<int>(hn::Lanes(D())); }

} // namespace

// Lanes over pixels: each lane sums its own pixel's terms in contractRay in cpu_trace.cpp's order.
// Unaligned loads and stores: the rows are std::vectors.
void ContractRayLanes(const RowContraction& row) {
  const D d;
  const int step = lanes();
  const V grow = hn::Set(d, 1.0 + 1e-6), factor = hn::Set(d, row.factor);
  for (int p = 0; p < row.width; p += step) {
    V sum = hn::Zero(d);
    for (int i = 0; i < row.n; ++i)
      sum = hn::Add(sum, hn::Mul(hn::LoadU(d, row.mt + i * row.stride + p), hn::Set(d, row.beta[i])));
    hn::StoreU(hn::Mul(hn::Mul(factor, sum), grow), d, row.bound + p);
    for (int k = 0; k < row.n; ++k) {
      V acc = hn::Zero(d);
      for (int i = 0; i < row.n; ++i)
        acc = hn::Add(acc, hn::Mul(hn::LoadU(d, row.mt + i * row.stride + p), hn::Set(d, row.s[i * row.n + k])));
      hn::StoreU(acc, d, row.c + k * row.stride + p);
    }
  }
}

// Coefficients k in the lanes, the last n mod lanes one by one (the rows are n long).
void ContractGradientLanes(int n, const double* mp, const double* dmp, const double* s, const double* ds,
                           double* cu, double* cv) {
  const D d;
  const int step = lanes();
  const int vectorEnd = n - n % step;
  for (int k = 0; k < vectorEnd; k += step) {
    V u = hn::Zero(d), v = hn::Zero(d);
    for (int i = 0; i < n; ++i) {
      u = hn::Add(u, hn::Mul(hn::Set(d, dmp[i]), hn::LoadU(d, s + i * n + k)));
      v = hn::Add(v, hn::Mul(hn::Set(d, mp[i]), hn::LoadU(d, ds + i * n + k)));
    }
    hn::StoreU(u, d, cu + k);
    hn::StoreU(v, d, cv + k);
  }
  for (int k = vectorEnd; k < n; ++k) {
    double u = 0.0, v = 0.0;
    for (int i = 0; i < n; ++i) {
      u += dmp[i] * s[i * n + k];
      v += mp[i] * ds[i * n + k];
    }
    cu[k] = u;
    cv[k] = v;
  }
}

} // namespace sc::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
