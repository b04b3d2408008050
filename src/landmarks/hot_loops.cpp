#include "landmarks/hot_loops.h"

#include <algorithm>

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

FT_ALWAYS_INLINE void project_body(const float* descriptors, const float* mean, const float* basis_t, int points,
                                   int length, int dims, float* __restrict phi) {
  for (int p = 0; p < points; ++p) {
    float* out = phi + static_cast<long>(p) * dims;
    const float* d = descriptors + static_cast<long>(p) * length;
    std::fill(out, out + dims, 0.0f);
    int k = 0;
    for (; k + 4 <= length; k += 4) {
      const float c0 = d[k] - mean[k], c1 = d[k + 1] - mean[k + 1];
      const float c2 = d[k + 2] - mean[k + 2], c3 = d[k + 3] - mean[k + 3];
      const float* b0 = basis_t + static_cast<long>(k) * dims;
      const float* b1 = b0 + dims;
      const float* b2 = b1 + dims;
      const float* b3 = b2 + dims;
      for (int j = 0; j < dims; ++j) out[j] += c0 * b0[j] + c1 * b1[j] + c2 * b2[j] + c3 * b3[j];
    }
    for (; k < length; ++k) {
      const float c = d[k] - mean[k];
      const float* b = basis_t + static_cast<long>(k) * dims;
      for (int j = 0; j < dims; ++j) out[j] += c * b[j];
    }
  }
}

#if FT_HAVE_AVX2_PATH
FT_TARGET_AVX2 void accumulate_avx2(const float* phi, const float* weights, int features, int outputs, float* out) {
  accumulate_body(phi, weights, features, outputs, out);
}
FT_TARGET_AVX2 void project_avx2(const float* descriptors, const float* mean, const float* basis_t, int points,
                                 int length, int dims, float* phi) {
  project_body(descriptors, mean, basis_t, points, length, dims, phi);
}
#endif

}  // namespace

bool cpu_has_avx2_fma() {
#if FT_HAVE_AVX2_PATH
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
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

void project_rows(const float* descriptors, const float* mean, const float* basis_t, int points, int length,
                  int dims, float* phi) {
#if FT_HAVE_AVX2_PATH
  if (cpu_has_avx2_fma()) return project_avx2(descriptors, mean, basis_t, points, length, dims, phi);
#endif
  project_body(descriptors, mean, basis_t, points, length, dims, phi);
}

}  // namespace ft
