// SC_SIMD_CLONES: a function built twice, over AVX2 where the CPU has it (x86-64-v3) and
// portably, chosen once at load time (GCC's target_clones). Files that use it are built with
// -ffp-contract=off (src/CMakeLists.txt), so both clones give the same doubles.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SC_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define SC_SIMD_CLONES
#endif
