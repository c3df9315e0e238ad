// The certified first root (core/certified_root.h, UniformBound in double) of many rays at
// once: the same finder, run in lockstep over the lanes of a SIMD vector (Highway, chosen at
// run time: AVX-512, AVX2, SSE4, SSSE3, or Highway's scalar emulation).
//
// Why: the scalar finder is a chain of data-dependent branches (a sign per coefficient, a
// choice of part per split), and on the CPU renderer's hot path it was half of a render. Rays of
// neighbouring pixels take nearly the same steps, so running 8 of them in the lanes of one
// AVX-512 vector wastes little: a lane whose ray is done idles until the chunk's last one is.
//
// Same answers, bit for bit: every lane computes what the scalar finder computes, in the same
// order of the same IEEE operations (no fused multiply-add: this file and the scalar finder's
// users are built with -ffp-contract=off), so found, w, next, certainty, touching and steps
// equal the scalar finder's on every target (tests/batch_root_test.cpp checks each target the
// CPU supports against certifiedFirstRoot). The scalar finder stays the reference.
#pragma once

#include "core/certified_root.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sc::cpu {

// Rays of one degree d in structure-of-arrays form: coefficient k of ray r at
// c[k * stride + r], its interval [a[r], b[r]] and its bound E (|ĉ_k − c_k| <= E).
// A ray with !(a < b) has no root there.
struct RayBatch {
  int degree = 0;
  int count = 0;
  int stride = 0;
  const double* c = nullptr;
  const double* a = nullptr;
  const double* b = nullptr;
  const double* bound = nullptr;
};

// One row's rays from the frustum form: c_k(p) = Σ_i M_pi S_ik and E_0(p) = factor Σ_i M_pi
// β_i (1 + 1e-6), in the order and operations of contractRay in cpu_trace.cpp, for the pixels p < width.
// s: S_ik at s[i * n + k]; mt: M_pi at mt[i * stride + p] (PixelBasis::transposed, zeros past
// the count, stride a multiple of 16); beta: the bound rows β_i. Out: c[k * stride + p],
// bound[p], up to the stride.
struct RowContraction {
  int n = 0;
  int width = 0;
  std::size_t stride = 0;
  const double* s = nullptr;
  const double* mt = nullptr;
  const double* beta = nullptr;
  double factor = 0.0;
  double* c = nullptr;
  double* bound = nullptr;
};
void contractRays(const RowContraction& row);

// One hit's coefficients of ∂g/∂u and ∂g/∂v: cu_k = Σ_i M'_pi S_ik, cv_k = Σ_i M_pi S'_ik
// (S, S' row-major, n x n), coefficients k in the lanes, each summed over i in order as the
// scalar loop did.
void contractGradient(int n, const double* mp, const double* dmp, const double* s, const double* ds, double* cu,
                      double* cv);

// out[r] = certifiedFirstRoot(ray r) for r < count, on the best target the CPU has.
void firstRootsBatch(const RayBatch& rays, const CertifiedOptions& options, CertifiedRoot* out);

// The target firstRootsBatch runs on here ("AVX3", "AVX2", "SSE4", "EMU128", ...).
std::string batchTargetName();

// For the tests: the targets compiled in and supported by this CPU, and a run on one of them
// (it returns the name of the target that ran).
std::vector<std::int64_t> batchTargets();
std::string batchTargetName(std::int64_t target);
std::string firstRootsBatchOn(std::int64_t target, const RayBatch& rays, const CertifiedOptions& options,
                              CertifiedRoot* out);
void contractRaysOn(std::int64_t target, const RowContraction& row);
void contractGradientOn(std::int64_t target, int n, const double* mp, const double* dmp, const double* s,
                        const double* ds, double* cu, double* cv);

} // namespace sc::cpu
