#pragma once
// SDRE_SIMD_CLONES before a free function compiles it twice on x86-64, for AVX2 and for the
// baseline (SSE2), and lets the loader pick one for the running CPU (GCC and Clang function
// multiversioning, an ifunc). For the few loops of the Schur method that run down contiguous
// columns, where AVX2 does four rows per instruction instead of two.
//
// AVX2 only, not FMA: the clones multiply and add exactly as the baseline does (element-wise
// loops, no reductions reordered, no fused multiply-add), so a result does not depend on the
// machine it was computed on. Only for functions that do not call Eigen: Eigen code built for
// other vector widths in one program breaks its alignment assumptions.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SDRE_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SDRE_SIMD_CLONES
#endif
