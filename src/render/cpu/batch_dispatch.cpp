// The choice of target for the lockstep finder and the contractions (batch_root.h): every
// Highway target built (src/CMakeLists.txt), the best this CPU supports, by hand.
#include "render/cpu/batch_root.h"

#include <algorithm>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/cpu/batch_dispatch.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include <hwy/highway.h>

// Each target's functions (batch_root.cpp, batch_contract.cpp).
HWY_BEFORE_NAMESPACE();
namespace sc::cpu::HWY_NAMESPACE {
void LockstepFirstRoots(const RayBatch& rays, const CertifiedOptions& opt, CertifiedRoot* out);
void ContractRayLanes(const RowContraction& row);
void ContractGradientLanes(int n, const double* mp, const double* dmp, const double* s, const double* ds,
                           double* cu, double* cv);
const char* TargetName();
} // namespace sc::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#if HWY_ARCH_X86
#include <cpuid.h>
#endif

namespace sc::cpu {
namespace {

// The dispatch, by hand: Highway's own (HWY_DYNAMIC_DISPATCH) needs libhwy.so, whose static
// initialiser calibrates a timer at every process start, a tenth of a whole Barth render. The
// features each x86 target is compiled for are HWY_TARGET_STR_* (hwy/ops/set_macros-inl.h);
// __builtin_cpu_supports also checks that the OS saves the AVX and AVX-512 registers.
using Finder = void (*)(const RayBatch&, const CertifiedOptions&, CertifiedRoot*);
using Contraction = void (*)(const RowContraction&);
using Gradient = void (*)(int, const double*, const double*, const double*, const double*, double*, double*);
using Name = const char* (*)();
struct Target {
  std::int64_t id;
  Finder finder;
  Contraction contract;
  Gradient gradient;
  Name name;
  bool supported;
};

#if HWY_ARCH_X86
bool hasSsse3() { return __builtin_cpu_supports("sse2") && __builtin_cpu_supports("ssse3"); }
bool hasSse4() {
  return hasSsse3() && __builtin_cpu_supports("sse4.1") && __builtin_cpu_supports("sse4.2") &&
         __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("aes");
}
// F16C from CPUID leaf 1 (ECX bit 29): clang 14's __builtin_cpu_supports does not know "f16c".
bool hasF16c() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  return __get_cpuid(1, &a, &b, &c, &d) != 0 && (c & bit_F16C) != 0;
}
bool hasAvx2() {
  return hasSse4() && __builtin_cpu_supports("avx") && __builtin_cpu_supports("avx2") &&
         __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("fma") && hasF16c();
}
bool hasAvx3() {
  return hasAvx2() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
         __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
}
#endif

// Best first; the fallback (Highway's scalar emulation) last, always there.
std::vector<Target> compiledTargets() {
  std::vector<Target> all;
  // One entry per target built (HWY_CHOOSE_X gives nullptr for one that was not).
#define SC_TARGET(ID, CHOOSE, SUPPORTED)                                                                               \
  if (CHOOSE(LockstepFirstRoots) != nullptr)                                                                           \
    all.push_back({ID, CHOOSE(LockstepFirstRoots), CHOOSE(ContractRayLanes), CHOOSE(ContractGradientLanes),            \
                   CHOOSE(TargetName), SUPPORTED});
#if HWY_ARCH_X86
  SC_TARGET(HWY_AVX3, HWY_CHOOSE_AVX3, hasAvx3())
  SC_TARGET(HWY_AVX2, HWY_CHOOSE_AVX2, hasAvx2())
  SC_TARGET(HWY_SSE4, HWY_CHOOSE_SSE4, hasSse4())
  SC_TARGET(HWY_SSSE3, HWY_CHOOSE_SSSE3, hasSsse3())
#endif
  SC_TARGET(0, HWY_CHOOSE_FALLBACK, true)
#undef SC_TARGET
  return all;
}

const std::vector<Target>& targets() {
  static const std::vector<Target> all = compiledTargets();
  return all;
}

const Target& best() {
  static const Target& chosen =
      *std::find_if(targets().begin(), targets().end(), [](const Target& t) { return t.supported; });
  return chosen;
}

} // namespace

void firstRootsBatch(const RayBatch& rays, const CertifiedOptions& options, CertifiedRoot* out) {
  best().finder(rays, options, out);
}

void contractRays(const RowContraction& row) { best().contract(row); }

void contractGradient(int n, const double* mp, const double* dmp, const double* s, const double* ds, double* cu,
                      double* cv) {
  best().gradient(n, mp, dmp, s, ds, cu, cv);
}

std::string batchTargetName() { return best().name(); }

std::vector<std::int64_t> batchTargets() {
  std::vector<std::int64_t> ids;
  for (const Target& t : targets())
    if (t.supported) ids.push_back(t.id);
  return ids;
}

namespace {
const Target& target(std::int64_t id) {
  return *std::find_if(targets().begin(), targets().end(), [&](const Target& t) { return t.id == id; });
}
} // namespace

std::string batchTargetName(std::int64_t id) { return target(id).name(); }

std::string firstRootsBatchOn(std::int64_t id, const RayBatch& rays, const CertifiedOptions& options,
                              CertifiedRoot* out) {
  const Target& t = target(id);
  t.finder(rays, options, out);
  return t.name();
}

void contractRaysOn(std::int64_t id, const RowContraction& row) { target(id).contract(row); }

void contractGradientOn(std::int64_t id, int n, const double* mp, const double* dmp, const double* s, const double* ds,
                        double* cu, double* cv) {
  target(id).gradient(n, mp, dmp, s, ds, cu, cv);
}

} // namespace sc::cpu
#endif
