#include "landmarks/hot_loops.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

#if FT_HAVE_AVX2_PATH
#include <cpuid.h>
#include <immintrin.h>
#endif

namespace ft {

namespace {

// Four input rows per pass over the output: a quarter of the load/store traffic
// on the accumulator, and independent multiply-adds for the vector units.
FT_ALWAYS_INLINE void accumulate_body(const float* phi, const float* weights, int features, int outputs,
                                      float* __restrict out) {
  int k = 0;
  for (; k + 4 <= features; k += 4) {
    const float c0 = phi[k], c1 = phi[k + 1], c2 = phi[k + 2], c3 = phi[k + 3];
    const float* w0 = weights + static_cast<long>(k) * outputs;
    const float* w1 = w0 + outputs;
    const float* w2 = w1 + outputs;
    const float* w3 = w2 + outputs;
    for (int j = 0; j < outputs; ++j) out[j] += c0 * w0[j] + c1 * w1[j] + c2 * w2[j] + c3 * w3[j];
  }
  for (; k < features; ++k) {
    const float c = phi[k];
    const float* w = weights + static_cast<long>(k) * outputs;
    for (int j = 0; j < outputs; ++j) out[j] += c * w[j];
  }
}

// The projections below take the descriptors as they are and start each
// output at -offset[j], offset = mean . basis (mean_projection: once per call of
// project_rows, once per model stage for project_rows_offset): (d - mean) . b = d . b - mean . b, so the inner loops multiply-add
// straight from the descriptors, without a subtraction per input value.
FT_ALWAYS_INLINE void project_body(const float* descriptors, const float* offset, const float* basis_t, int points,
                                   int length, int dims, float* __restrict phi) {
  for (int p = 0; p < points; ++p) {
    float* out = phi + static_cast<long>(p) * dims;
    const float* d = descriptors + static_cast<long>(p) * length;
    for (int j = 0; j < dims; ++j) out[j] = -offset[j];
    int k = 0;
    for (; k + 4 <= length; k += 4) {
      const float c0 = d[k], c1 = d[k + 1], c2 = d[k + 2], c3 = d[k + 3];
      const float* b0 = basis_t + static_cast<long>(k) * dims;
      const float* b1 = b0 + dims;
      const float* b2 = b1 + dims;
      const float* b3 = b2 + dims;
      for (int j = 0; j < dims; ++j) out[j] += c0 * b0[j] + c1 * b1[j] + c2 * b2[j] + c3 * b3[j];
    }
    for (; k < length; ++k) {
      const float c = d[k];
      const float* b = basis_t + static_cast<long>(k) * dims;
      for (int j = 0; j < dims; ++j) out[j] += c * b[j];
    }
  }
}

#if defined(__GNUC__)
// Eight floats as one value (GCC/clang vector extension): one AVX register in
// the AVX2 build, two SSE registers in the default one. Loads and stores go
// through memcpy, never through a function returning one (that would change
// the ABI between the two builds).
typedef float Floats8 __attribute__((vector_size(32)));

#if FT_HAVE_AVX2_PATH
// 8N outputs (N <= 4) of two points at once (compiled for AVX2 only, like the
// update below): 2N accumulators, each updated once per input value, so the
// multiply-adds of one input overlap instead of waiting on each other, and each
// basis row is loaded once for both points.
// (The unroll pragmas keep the accumulators in registers; without them GCC 12
// kept the arrays on the stack.)
template <int N>
FT_TARGET_AVX2 FT_ALWAYS_INLINE void project_two_points(const float* d0, const float* d1, const float* offset,
                                                        const float* basis_t, int length, int dims, int j0,
                                                        float* out0, float* out1) {
  Floats8 a[N], b[N];
#pragma GCC unroll 4
  for (int v = 0; v < N; ++v) {
    std::memcpy(&a[v], offset + j0 + 8 * v, sizeof(a[v]));
    a[v] = -a[v];
    b[v] = a[v];
  }
#pragma GCC unroll 1
  for (int k = 0; k < length; ++k) {
    const float c0 = d0[k], c1 = d1[k];
    const float* row = basis_t + static_cast<long>(k) * dims + j0;
#pragma GCC unroll 4
    for (int v = 0; v < N; ++v) {
      Floats8 x;
      std::memcpy(&x, row + 8 * v, sizeof(x));
      a[v] += c0 * x;
      b[v] += c1 * x;
    }
  }
#pragma GCC unroll 4
  for (int v = 0; v < N; ++v) {
    std::memcpy(out0 + j0 + 8 * v, &a[v], sizeof(a[v]));
    std::memcpy(out1 + j0 + 8 * v, &b[v], sizeof(b[v]));
  }
}

// out[j0 .. j0 + 8N) += phi . weights[:, j0 .. j0 + 8N): the accumulators stay in
// registers for the whole pass (the row-by-row loop above stores and reloads
// `out` every four inputs, a store-to-load chain that made it ~3x slower than
// this in a micro-benchmark). Up to 4 vectors, two sets (even and odd inputs)
// so consecutive multiply-adds do not wait on each other; from 5 to 8 one set
// is already enough chains to fill the vector units.
// Eight weights, or one, as floats: from floats, or from IEEE half floats
// (F16C). These and the blocked update below are compiled for AVX2 + F16C only
// (the AVX2 path is their one user).
FT_TARGET_AVX2 FT_ALWAYS_INLINE void load8(const float* p, Floats8& v) { std::memcpy(&v, p, sizeof(v)); }
FT_TARGET_AVX2 FT_ALWAYS_INLINE float load1(const float* p) { return *p; }
FT_TARGET_AVX2 FT_ALWAYS_INLINE void load8(const uint16_t* p, Floats8& v) {
  const __m256 x = _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
  std::memcpy(&v, &x, sizeof(v));
}
FT_TARGET_AVX2 FT_ALWAYS_INLINE float load1(const uint16_t* p) { return _cvtsh_ss(*p); }

template <int N, typename Weight>
FT_TARGET_AVX2 FT_ALWAYS_INLINE void accumulate_columns(const float* phi, const Weight* weights, int features,
                                                        int outputs, int j0, float* out) {
  constexpr int kSets = N <= 4 ? 2 : 1;
  Floats8 acc[kSets][N] = {};
  int k = 0;
  for (; k + kSets <= features; k += kSets) {
    for (int set = 0; set < kSets; ++set) {
      const float c = phi[k + set];
      const Weight* w = weights + static_cast<long>(k + set) * outputs + j0;
      for (int v = 0; v < N; ++v) {
        Floats8 x;
        load8(w + 8 * v, x);
        acc[set][v] += c * x;
      }
    }
  }
  for (; k < features; ++k) {
    const float c = phi[k];
    const Weight* w = weights + static_cast<long>(k) * outputs + j0;
    for (int v = 0; v < N; ++v) {
      Floats8 x;
      load8(w + 8 * v, x);
      acc[0][v] += c * x;
    }
  }
  for (int v = 0; v < N; ++v) {
    Floats8 o;
    std::memcpy(&o, out + j0 + 8 * v, sizeof(o));
    for (int set = 0; set < kSets; ++set) o += acc[set][v];
    std::memcpy(out + j0 + 8 * v, &o, sizeof(o));
  }
}

// Columns [j0, j0 + 8 * vectors), vectors in 1..8, in one pass.
template <typename Weight>
FT_TARGET_AVX2 FT_ALWAYS_INLINE void accumulate_vectors(const float* phi, const Weight* weights, int features,
                                                        int outputs, int j0, int vectors, float* out) {
  switch (vectors) {
    case 1: return accumulate_columns<1>(phi, weights, features, outputs, j0, out);
    case 2: return accumulate_columns<2>(phi, weights, features, outputs, j0, out);
    case 3: return accumulate_columns<3>(phi, weights, features, outputs, j0, out);
    case 4: return accumulate_columns<4>(phi, weights, features, outputs, j0, out);
    case 5: return accumulate_columns<5>(phi, weights, features, outputs, j0, out);
    case 6: return accumulate_columns<6>(phi, weights, features, outputs, j0, out);
    case 7: return accumulate_columns<7>(phi, weights, features, outputs, j0, out);
    default: return accumulate_columns<8>(phi, weights, features, outputs, j0, out);
  }
}

// Up to 64 columns (the shipped ranks, 40 and 64) in a single pass, so the
// weights stream through once, row after row; wider outputs in passes of 64;
// the last < 8 columns one by one. The AVX2 path only, like project_blocked.
template <typename Weight>
FT_TARGET_AVX2 FT_ALWAYS_INLINE void accumulate_blocked(const float* phi, const Weight* weights, int features,
                                                        int outputs, float* out) {
  int j0 = 0;
  while (outputs - j0 >= 8) {
    const int vectors = std::min(8, (outputs - j0) / 8);
    accumulate_vectors(phi, weights, features, outputs, j0, vectors, out);
    j0 += 8 * vectors;
  }
  for (; j0 < outputs; ++j0) {
    float sum = 0.0f;
    for (int k = 0; k < features; ++k) sum += phi[k] * load1(weights + static_cast<long>(k) * outputs + j0);
    out[j0] += sum;
  }
}

// The pairs of points through project_two_points, 32 outputs at a time, then
// the last 8, 16 or 24, when dims is a multiple of 8; otherwise, and for an
// odd last point, project_body. The AVX2 path only: split into SSE halves, the
// pairs ran 6x slower than project_body.
FT_TARGET_AVX2 FT_ALWAYS_INLINE void project_blocked(const float* descriptors, const float* offset,
                                                     const float* basis_t, int points, int length, int dims,
                                                     float* phi) {
  if (dims % 8 != 0) return project_body(descriptors, offset, basis_t, points, length, dims, phi);
  int p = 0;
  for (; p + 2 <= points; p += 2) {
    const float* d0 = descriptors + static_cast<long>(p) * length;
    const float* d1 = d0 + length;
    float* out0 = phi + static_cast<long>(p) * dims;
    float* out1 = out0 + dims;
    int j0 = 0;
    for (; j0 + 32 <= dims; j0 += 32) project_two_points<4>(d0, d1, offset, basis_t, length, dims, j0, out0, out1);
    switch ((dims - j0) / 8) {
      case 3: project_two_points<3>(d0, d1, offset, basis_t, length, dims, j0, out0, out1); break;
      case 2: project_two_points<2>(d0, d1, offset, basis_t, length, dims, j0, out0, out1); break;
      case 1: project_two_points<1>(d0, d1, offset, basis_t, length, dims, j0, out0, out1); break;
      default: break;
    }
  }
  if (p < points)
    project_body(descriptors + static_cast<long>(p) * length, offset, basis_t, points - p, length, dims,
                 phi + static_cast<long>(p) * dims);
}

// 16N outputs (N <= 2) of P points (P <= 8) at once in 16-float registers: per
// input value one load of each basis vector for all P points and P*N
// multiply-adds, each taking its descriptor value as a broadcast memory
// operand (2N + P*N <= 18 of the 32 registers). Each output is the same chain
// of fused multiply-adds over k as in project_two_points, so the results are
// equal.
template <int P, int N>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void project_points_512(const float* d, const float* offset, const float* basis_t,
                                                          int length, int dims, int j0, float* out) {
  __m512 acc[P][N];
#pragma GCC unroll 2
  for (int v = 0; v < N; ++v) {
    const __m512 start = _mm512_sub_ps(_mm512_setzero_ps(), _mm512_loadu_ps(offset + j0 + 16 * v));
#pragma GCC unroll 8
    for (int q = 0; q < P; ++q) acc[q][v] = start;
  }
#pragma GCC unroll 1
  for (int k = 0; k < length; ++k) {
    const float* row = basis_t + static_cast<long>(k) * dims + j0;
    __m512 x[N];
#pragma GCC unroll 2
    for (int v = 0; v < N; ++v) x[v] = _mm512_loadu_ps(row + 16 * v);
#pragma GCC unroll 8
    for (int q = 0; q < P; ++q) {
      const __m512 c = _mm512_set1_ps(d[static_cast<long>(q) * length + k]);
#pragma GCC unroll 2
      for (int v = 0; v < N; ++v) acc[q][v] = _mm512_fmadd_ps(c, x[v], acc[q][v]);
    }
  }
#pragma GCC unroll 8
  for (int q = 0; q < P; ++q)
#pragma GCC unroll 2
    for (int v = 0; v < N; ++v) _mm512_storeu_ps(out + static_cast<long>(q) * dims + j0 + 16 * v, acc[q][v]);
}

// P points, all outputs: 32 at a time, then the last 16.
template <int P>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void project_group_512(const float* d, const float* offset, const float* basis_t,
                                                         int length, int dims, float* out) {
  int j0 = 0;
  for (; j0 + 32 <= dims; j0 += 32) project_points_512<P, 2>(d, offset, basis_t, length, dims, j0, out);
  if (j0 < dims) project_points_512<P, 1>(d, offset, basis_t, length, dims, j0, out);
}

// Groups of eight points, then one of four, through project_points_512 when
// dims is a multiple of 16; the last 1-3 points (and other dims) through the
// AVX2 loops.
FT_TARGET_AVX512 void project_avx512(const float* descriptors, const float* offset, const float* basis_t, int points,
                                     int length, int dims, float* phi) {
  if (dims % 16 != 0) return project_blocked(descriptors, offset, basis_t, points, length, dims, phi);
  int p = 0;
  for (; p + 8 <= points; p += 8)
    project_group_512<8>(descriptors + static_cast<long>(p) * length, offset, basis_t, length, dims,
                         phi + static_cast<long>(p) * dims);
  for (; p + 4 <= points; p += 4)
    project_group_512<4>(descriptors + static_cast<long>(p) * length, offset, basis_t, length, dims,
                         phi + static_cast<long>(p) * dims);
  if (p < points)
    project_blocked(descriptors + static_cast<long>(p) * length, offset, basis_t, points - p, length, dims,
                    phi + static_cast<long>(p) * dims);
}

#endif  // FT_HAVE_AVX2_PATH
#endif

#if FT_HAVE_AVX2_PATH
FT_TARGET_AVX2 void accumulate_avx2(const float* phi, const float* weights, int features, int outputs, float* out) {
  accumulate_blocked(phi, weights, features, outputs, out);
}
FT_TARGET_AVX2 void accumulate_half_avx2(const float* phi, const uint16_t* weights, int features, int outputs,
                                         float* out) {
  accumulate_blocked(phi, weights, features, outputs, out);
}
FT_TARGET_AVX2 void project_avx2(const float* descriptors, const float* offset, const float* basis_t, int points,
                                 int length, int dims, float* phi) {
  project_blocked(descriptors, offset, basis_t, points, length, dims, phi);
}
#endif

#if FT_HAVE_AVX2_PATH
// F16C (CPUID leaf 1, ECX bit 29), read directly: clang's __builtin_cpu_supports
// does not know "f16c".
bool cpu_has_f16c() {
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  return __get_cpuid(1, &eax, &ebx, &ecx, &edx) != 0 && (ecx & bit_F16C) != 0;
}
#endif

// An environment switch such as FT_PORTABLE_LOOPS=1: set, non-empty and not "0".
bool env_switch_on(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && v[0] != '\0' && v[0] != '0';
}

}  // namespace

bool cpu_has_avx2_fma() {
#if FT_HAVE_AVX2_PATH
  // FT_PORTABLE_LOOPS=1 in the environment takes the portable loops even on an
  // AVX2 CPU: how the tests cover the code other CPUs run.
  static const bool has = !env_switch_on("FT_PORTABLE_LOOPS") && __builtin_cpu_supports("avx2") &&
                          __builtin_cpu_supports("fma") && cpu_has_f16c();
  return has;
#else
  return false;
#endif
}

bool cpu_has_avx512() {
#if FT_HAVE_AVX2_PATH && defined(__GNUC__)
  static const bool has = cpu_has_avx2_fma() && __builtin_cpu_supports("avx512f") && !env_switch_on("FT_NO_AVX512");
  return has;
#else
  return false;
#endif
}

void accumulate_linear(const float* phi, const float* weights, int features, int outputs, float* out) {
#if FT_HAVE_AVX2_PATH
  if (cpu_has_avx2_fma()) return accumulate_avx2(phi, weights, features, outputs, out);
#endif
  accumulate_body(phi, weights, features, outputs, out);
}

void accumulate_linear_half(const float* phi, const uint16_t* weights_half, const float* weights, int features,
                            int outputs, float* out) {
#if FT_HAVE_AVX2_PATH
  if (cpu_has_avx2_fma()) return accumulate_half_avx2(phi, weights_half, features, outputs, out);
#endif
  (void)weights_half;
  accumulate_body(phi, weights, features, outputs, out);
}

void mean_projection(const float* mean, const float* basis_t, int length, int dims, float* offset) {
  std::fill(offset, offset + dims, 0.0f);
  for (int k = 0; k < length; ++k) {
    const float* row = basis_t + static_cast<long>(k) * dims;
    for (int j = 0; j < dims; ++j) offset[j] += mean[k] * row[j];
  }
}

void project_rows_offset(const float* descriptors, const float* offset, const float* basis_t, int points, int length,
                         int dims, float* phi) {
#if FT_HAVE_AVX2_PATH && defined(__GNUC__)
  if (cpu_has_avx512()) return project_avx512(descriptors, offset, basis_t, points, length, dims, phi);
#endif
#if FT_HAVE_AVX2_PATH
  if (cpu_has_avx2_fma()) return project_avx2(descriptors, offset, basis_t, points, length, dims, phi);
#endif
  project_body(descriptors, offset, basis_t, points, length, dims, phi);
}

void project_rows(const float* descriptors, const float* mean, const float* basis_t, int points, int length,
                  int dims, float* phi) {
  // The offset is computed in the generic build (mean_projection), the same on
  // every path, so the vector paths agree exactly.
  constexpr int kOnStack = 256;
  float on_stack[kOnStack];
  std::vector<float> on_heap(dims > kOnStack ? static_cast<size_t>(dims) : 0);
  float* offset = dims > kOnStack ? on_heap.data() : on_stack;
  mean_projection(mean, basis_t, length, dims, offset);
  project_rows_offset(descriptors, offset, basis_t, points, length, dims, phi);
}

}  // namespace ft
