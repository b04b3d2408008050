// The landmark stage's hot loops, compiled twice on x86-64: for CPUs with AVX2
// and FMA, and for plain x86-64 (SSE2); the faster one is chosen once at run
// time from the CPU's feature flags (cpu_has_avx2_fma). Elsewhere one portable
// version.
//
// Represents: plain blocked loops the compiler vectorises: the descriptor
// projection and the stage's linear update (descriptor.cpp dispatches its own
// loops the same way); on CPUs with AVX-512 the projection has a third version,
// eight points at a time in 16-float registers. Results agree between the
// versions to float rounding (the AVX2 and AVX-512 projections exactly: the
// same fused multiply-adds in the same order).
// Thread safety: pure functions.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define FT_HAVE_AVX2_PATH 1
#define FT_TARGET_AVX2 __attribute__((target("avx2,fma,f16c")))
#define FT_TARGET_AVX512 __attribute__((target("avx512f,avx2,fma,f16c")))
#define FT_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define FT_HAVE_AVX2_PATH 0
#define FT_TARGET_AVX2
#define FT_ALWAYS_INLINE inline
#endif

// GCC 12 warns inside its own AVX-512 headers that a value "may be used
// uninitialized" (the self-initialised _mm512_undefined_ps() behind sqrt, min,
// max, permutes, gathers and extracts): a false positive. These bracket the
// AVX-512 loops to silence it there only.
#if defined(__GNUC__) && !defined(__clang__)
#define FT_AVX512_WARNINGS_OFF \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")
#define FT_AVX512_WARNINGS_ON _Pragma("GCC diagnostic pop")
#else
#define FT_AVX512_WARNINGS_OFF
#define FT_AVX512_WARNINGS_ON
#endif

#include <cstdint>

namespace ft {

// True on x86-64 CPUs with AVX2, FMA and F16C (checked once; every AVX2 CPU
// has F16C), unless the environment sets FT_PORTABLE_LOOPS=1 (tests use it to
// run the portable loops).
bool cpu_has_avx2_fma();

// True where cpu_has_avx2_fma() is and the CPU (and OS) also run AVX-512F,
// unless the environment sets FT_NO_AVX512=1 (tests use it to run the AVX2
// loops on such a CPU). project_rows() then takes 16-wide loops.
bool cpu_has_avx512();

// phi[p][j] = sum_k (descriptors[p][k] - mean[k]) * basis_t[k][j] for `points`
// descriptors of `length` values; basis_t is length x dims, row-major. Computed
// as sum_k descriptors[p][k] * basis_t[k][j] - (mean . basis_t)[j], the second
// term once per call (mean_projection, then project_rows_offset).
void project_rows(const float* descriptors, const float* mean, const float* basis_t, int points, int length,
                  int dims, float* phi);

// offset[j] = sum_k mean[k] * basis_t[k][j]: the term project_rows subtracts,
// for a caller that projects through one basis many times (a model's stage).
void mean_projection(const float* mean, const float* basis_t, int length, int dims, float* offset);

// project_rows with that term given: the same result, bit for bit.
void project_rows_offset(const float* descriptors, const float* offset, const float* basis_t, int points, int length,
                         int dims, float* phi);

// out[j] += sum_k phi[k] * weights[k][j]: weights is features x outputs, row-major.
void accumulate_linear(const float* phi, const float* weights, int features, int outputs, float* out);

// The same product with the weights given twice: as floats and as IEEE half
// floats (the same matrix, rounded). The AVX2 path streams the halves: a stage's
// weights (68 x 32 x rank floats, 0.35-0.56 MB) do not stay in cache from one
// frame to the next, so the update waits on memory, and halves are half the
// bytes (docs/landmarks.md has the timings). The portable path uses the
// floats; the two agree to the halves' rounding (relative 2^-11 per weight).
void accumulate_linear_half(const float* phi, const uint16_t* weights_half, const float* weights, int features,
                            int outputs, float* out);

}  // namespace ft
