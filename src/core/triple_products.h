// G from F in triple-double (FrustumForm from kTripleDoubleDegree): the three mode products
// G = F ×1 Ω^-1 ×2 Ω^-1 ×3 Ω^-1 over planes of doubles (core/triple_double.h, TripleDoubles),
// over AVX2 vectors where the CPU has them and on up to `threads` threads.
#pragma once

#include "core/triple_double.h"

#include <vector>

namespace sc {

// `tensor` holds an n x n x n tensor, index (p n + q) n + r; on return it holds
// Σ_pqr X_ip X_jq X_kr tensor_pqr at (i n + j) n + k, X = `inverse` (n x n, row-major). Each
// product's sums within 4 n^2 (n + 4) 2^-159 of Σ |X_ip| |its input| along its axis (the worst
// case, triple_products.cpp; measured ~2^-155). `scratch`: whatever it holds, resized.
void tripleModeProducts(const std::vector<TripleDouble>& inverse, int n, TripleDoubles& tensor,
                        TripleDoubles& scratch, int threads);

} // namespace sc
