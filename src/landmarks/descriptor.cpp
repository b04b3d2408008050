#include "landmarks/descriptor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <utility>

#include "landmarks/hot_loops.h"

#if FT_HAVE_AVX2_PATH
#include <immintrin.h>
#endif

namespace ft {

namespace {

constexpr float kTwoPi = 6.283185307179586f;

// Per patch offset (column or row): the Gaussian weight times the tent weight of
// each of the 4 cells (zero outside the cell's tent). Depends only on the cell
// size. Segment k (0..4) is the run of offsets where only cells k-1 and k can
// have weight: [segment_begin[k], segment_begin[k + 1]).
struct AxisWeights {
  float w[4][4 * kMaxCell];
  int segment_begin[6];
};

AxisWeights make_axis_weights(int cell) {
  AxisWeights a{};
  const float c = static_cast<float>(cell);
  const float sigma = 2.0f * c;
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4 * cell; ++i) {
      float u = static_cast<float>(i) - 2.0f * c + 0.5f;  // pixel centre relative to the patch centre
      float g = std::exp(-u * u / (2.0f * sigma * sigma));
      float tent = std::max(0.0f, 1.0f - std::fabs(u / c + 1.5f - static_cast<float>(j)));  // cell j centred at j
      a.w[j][i] = g * tent;
    }
  }
  // Offset i sits at u = (i + 0.5) / cell - 0.5 in cell units: segment floor(u) + 1.
  for (int k = 0; k <= 5; ++k) a.segment_begin[k] = 4 * cell;
  for (int i = 4 * cell - 1; i >= 0; --i) {
    const int k = static_cast<int>(std::floor((static_cast<float>(i) + 0.5f) / c - 0.5f)) + 1;
    for (int j = 0; j <= k; ++j) a.segment_begin[j] = i;
  }
  return a;
}

const AxisWeights& axis_weights(int cell) {
  static const std::array<AxisWeights, kMaxCell + 1> table = [] {
    std::array<AxisWeights, kMaxCell + 1> t{};
    for (int c = 1; c <= kMaxCell; ++c) t[c] = make_axis_weights(c);
    return t;
  }();
  return table[cell];
}

#if defined(__GNUC__)
// The 8 orientation bins as one vector: one AVX register in the AVX2 build of
// the loops below, two SSE registers in the default one (GCC/clang vector
// extension, so one source serves both).
typedef float Bins8 __attribute__((vector_size(32)));

// (Loads and stores go through memcpy, never a function returning a Bins8:
// that would change the ABI between the two builds.)
FT_ALWAYS_INLINE void add_scaled8(float* acc, const float* v, float w) {
  Bins8 a, b;
  std::memcpy(&a, acc, sizeof(a));
  std::memcpy(&b, v, sizeof(b));
  a += w * b;
  std::memcpy(acc, &a, sizeof(a));
}

// The 4 cell columns' weighted sums of one patch row over pixels [begin, end):
// sums[cx] = sum_i weights[cx][i] * the 8 bins of pixel i (weights are zero
// outside a column's span). All four columns in one pass, two pixels per step:
// eight independent accumulator chains, so the multiply-adds are bound by
// throughput, not by the latency of one running sum (which made the one-column,
// one-chain version four times slower).
FT_ALWAYS_INLINE void row_cell_sums(const float* rows, const float (*weights)[4 * kMaxCell], int begin, int end,
                                    float (*sums)[kOrientationBins]) {
  Bins8 even[4] = {}, odd[4] = {};
  int i = begin;
  for (; i + 2 <= end; i += 2) {
    Bins8 p, q;
    std::memcpy(&p, rows + static_cast<size_t>(i) * kOrientationBins, sizeof(p));
    std::memcpy(&q, rows + static_cast<size_t>(i + 1) * kOrientationBins, sizeof(q));
    for (int cx = 0; cx < 4; ++cx) {
      even[cx] += weights[cx][i] * p;
      odd[cx] += weights[cx][i + 1] * q;
    }
  }
  if (i < end) {
    Bins8 p;
    std::memcpy(&p, rows + static_cast<size_t>(i) * kOrientationBins, sizeof(p));
    for (int cx = 0; cx < 4; ++cx) even[cx] += weights[cx][i] * p;
  }
  for (int cx = 0; cx < 4; ++cx) {
    Bins8 s = even[cx] + odd[cx];
    std::memcpy(sums[cx], &s, sizeof(s));
  }
}

// Four rows' accumulators of one cell column, as named values: GCC keeps
// these in registers where it spilled an indexed array to the stack.
struct FourRows {
  Bins8 r0, r1, r2, r3;
};

// One segment of four patch rows at once: `left` collects cell column K-1,
// `right` column K (the only two with weight there). Four rows give eight
// independent accumulator chains with two multiply-adds per loaded value,
// where a single row needed all four columns' (mostly zero) weights to keep
// enough chains busy.
template <int K>
FT_ALWAYS_INLINE void segment_of_four_rows(const float* const* rows, const float (*weights)[4 * kMaxCell], int begin,
                                           int end, FourRows& left, FourRows& right) {
  const float *p0 = rows[0], *p1 = rows[1], *p2 = rows[2], *p3 = rows[3];
  for (int i = begin; i < end; ++i) {
    const size_t at = static_cast<size_t>(i) * kOrientationBins;
    Bins8 v0, v1, v2, v3;
    std::memcpy(&v0, p0 + at, sizeof(v0));
    std::memcpy(&v1, p1 + at, sizeof(v1));
    std::memcpy(&v2, p2 + at, sizeof(v2));
    std::memcpy(&v3, p3 + at, sizeof(v3));
    if constexpr (K >= 1) {
      const float wl = weights[K - 1][i];
      left.r0 += wl * v0, left.r1 += wl * v1, left.r2 += wl * v2, left.r3 += wl * v3;
    }
    if constexpr (K <= 3) {
      const float wr = weights[K][i];
      right.r0 += wr * v0, right.r1 += wr * v1, right.r2 += wr * v2, right.r3 += wr * v3;
    }
  }
}

FT_ALWAYS_INLINE void store_column(const FourRows& acc, int cx, float (*sums)[4][kOrientationBins]) {
  std::memcpy(sums[0][cx], &acc.r0, sizeof(acc.r0));
  std::memcpy(sums[1][cx], &acc.r1, sizeof(acc.r1));
  std::memcpy(sums[2][cx], &acc.r2, sizeof(acc.r2));
  std::memcpy(sums[3][cx], &acc.r3, sizeof(acc.r3));
}

// sums[q][cx] = the weighted sum of cell column cx over pixels [begin, end) of rows[q], q = 0..3.
FT_ALWAYS_INLINE void four_rows_cell_sums(const float* const* rows, const float (*weights)[4 * kMaxCell],
                                          const int* segment_begin, int begin, int end,
                                          float (*sums)[4][kOrientationBins]) {
  auto lo = [&](int k) { return std::max(segment_begin[k], begin); };
  auto hi = [&](int k) { return std::min(segment_begin[k + 1], end); };
  FourRows a{}, b{};
  segment_of_four_rows<0>(rows, weights, lo(0), hi(0), a, b);  // b: column 0
  segment_of_four_rows<1>(rows, weights, lo(1), hi(1), b, a);  // a: column 1
  store_column(b, 0, sums);
  b = FourRows{};
  segment_of_four_rows<2>(rows, weights, lo(2), hi(2), a, b);  // b: column 2
  store_column(a, 1, sums);
  a = FourRows{};
  segment_of_four_rows<3>(rows, weights, lo(3), hi(3), b, a);  // a: column 3
  store_column(b, 2, sums);
  segment_of_four_rows<4>(rows, weights, lo(4), hi(4), a, b);
  store_column(a, 3, sums);
}

// Sum of squares of a descriptor, eight lanes at a time.
FT_ALWAYS_INLINE float sum_of_squares(const float* d) {
  Bins8 a = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < kDescriptorSize; i += kOrientationBins) {
    Bins8 b;
    std::memcpy(&b, d + i, sizeof(b));
    a += b * b;
  }
  return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
}

FT_ALWAYS_INLINE float sum_of_values(const float* d) {
  Bins8 a = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < kDescriptorSize; i += kOrientationBins) {
    Bins8 b;
    std::memcpy(&b, d + i, sizeof(b));
    a += b;
  }
  return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
}
#else
FT_ALWAYS_INLINE void add_scaled8(float* acc, const float* v, float w) {
  for (int o = 0; o < kOrientationBins; ++o) acc[o] += w * v[o];
}

FT_ALWAYS_INLINE float sum_of_squares(const float* d) {
  float s = 0.0f;
  for (int i = 0; i < kDescriptorSize; ++i) s += d[i] * d[i];
  return s;
}

FT_ALWAYS_INLINE float sum_of_values(const float* d) {
  float s = 0.0f;
  for (int i = 0; i < kDescriptorSize; ++i) s += d[i];
  return s;
}

FT_ALWAYS_INLINE void row_cell_sums(const float* rows, const float (*weights)[4 * kMaxCell], int begin, int end,
                                    float (*sums)[kOrientationBins]) {
  for (int cx = 0; cx < 4; ++cx) {
    std::fill(sums[cx], sums[cx] + kOrientationBins, 0.0f);
    for (int i = begin; i < end; ++i)
      add_scaled8(sums[cx], rows + static_cast<size_t>(i) * kOrientationBins, weights[cx][i]);
  }
}

FT_ALWAYS_INLINE void four_rows_cell_sums(const float* const* rows, const float (*weights)[4 * kMaxCell],
                                          const int* /*segment_begin*/, int begin, int end,
                                          float (*sums)[4][kOrientationBins]) {
  for (int q = 0; q < 4; ++q) row_cell_sums(rows[q], weights, begin, end, sums[q]);
}
#endif

// hist[cy] += w_cy(r) * sums, for the cell rows cy that patch row r has
// weight in: one row's cell-column sums spread over the cell rows (separable
// weights).
FT_ALWAYS_INLINE void spread_row_sums(const AxisWeights& w, int r, const float (*sums)[kOrientationBins],
                                      float (*hist)[4][kOrientationBins]) {
  for (int cy = 0; cy < 4; ++cy)
    if (w.w[cy][r] != 0.0f)
      for (int cx = 0; cx < 4; ++cx) add_scaled8(hist[cy][cx], sums[cx], w.w[cy][r]);
}

FT_ALWAYS_INLINE float angle_of(float y, float x) {
  // Octant reduction by selects, no branches: with -fno-trapping-math the
  // compiler vectorises the loops that call this (see CMakeLists.txt).
  float ax = std::fabs(x), ay = std::fabs(y);
  bool steep = ay > ax;
  float mx = steep ? ay : ax, mn = steep ? ax : ay;
  float a = mn / (mx + 1e-20f);
  float s = a * a;
  float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
  r = steep ? 1.57079637f - r : r;
  r = x < 0.0f ? 3.14159274f - r : r;
  r = y < 0.0f ? kTwoPi - r : r;
  return r >= kTwoPi ? r - kTwoPi : r;
}

// Pixels per step of the gradient loop: one AVX register of floats.
constexpr int kLanes = 8;

// Gradient magnitude and angle (in bins) of pixels [begin, end) of one row, from
// the three float rows around it. Whole steps of kLanes pixels, so the compiler
// emits one vector loop and no scalar tail (on ~130-pixel rows the tail had cost
// as much as the vector part): the rows must be readable from begin - 1 to
// end + kLanes, and mag/angle writable up to end + kLanes.
FT_ALWAYS_INLINE void gradient_row_body(const float* __restrict up, const float* __restrict row,
                                        const float* __restrict down, int begin, int end, float* __restrict mag,
                                        float* __restrict angle) {
  const float to_bins = static_cast<float>(kOrientationBins) / kTwoPi;
  const int steps = (end - begin + kLanes - 1) / kLanes;
  for (int step = 0; step < steps; ++step) {
    const int x0 = begin + step * kLanes;
    for (int k = 0; k < kLanes; ++k) {
      const int x = x0 + k;
      float gx = row[x + 1] - row[x - 1];
      float gy = down[x] - up[x];
      mag[x] = std::sqrt(gx * gx + gy * gy);
      angle[x] = angle_of(gy, gx) * to_bins;
    }
  }
}

#if FT_HAVE_AVX2_PATH
FT_TARGET_AVX2 void gradient_row_avx2(const float* up, const float* row, const float* down, int begin, int end,
                                      float* mag, float* angle) {
  gradient_row_body(up, row, down, begin, end, mag, angle);
}
#endif

void gradient_row(const float* up, const float* row, const float* down, int begin, int end, float* mag,
                  float* angle) {
#if FT_HAVE_AVX2_PATH
  if (cpu_has_avx2_fma()) return gradient_row_avx2(up, row, down, begin, end, mag, angle);
#endif
  gradient_row_body(up, row, down, begin, end, mag, angle);
}

// Splits each pixel's magnitude between its two nearest orientation bins:
// bin o gets mag * max(0, 1 - d) with d the circular distance (in bins) from
// the pixel's angle to o. Every bin is written, so no zeroing pass and no
// scattered stores. The portable version: a plain loop.
FT_ALWAYS_INLINE void split_row_scalar(const float* __restrict mag, const float* __restrict angle, int w,
                                       float* __restrict out) {
  for (int x = 0; x < w; ++x) {
    for (int o = 0; o < kOrientationBins; ++o) {
      float d = std::fabs(angle[x] - static_cast<float>(o));
      d = std::min(d, static_cast<float>(kOrientationBins) - d);
      out[static_cast<size_t>(x) * kOrientationBins + o] = mag[x] * std::max(0.0f, 1.0f - d);
    }
  }
}

#if FT_HAVE_AVX2_PATH
// The AVX2 build: all 8 bins of a pixel in one register. (Split into SSE halves
// the vector selects ran slower than the plain loop above, which the portable
// build keeps.)
FT_TARGET_AVX2 void split_row_avx2(const float* __restrict mag, const float* __restrict angle, int w,
                                   float* __restrict out) {
  const Bins8 bins = {0, 1, 2, 3, 4, 5, 6, 7};
  const Bins8 zero = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int x = 0; x < w; ++x) {
    Bins8 d = angle[x] - bins;
    d = d < zero ? -d : d;
    Bins8 wrapped = static_cast<float>(kOrientationBins) - d;
    d = wrapped < d ? wrapped : d;
    Bins8 weight = 1.0f - d;
    weight = weight > zero ? weight : zero;
    Bins8 v = mag[x] * weight;
    std::memcpy(out + static_cast<size_t>(x) * kOrientationBins, &v, sizeof(v));
  }
}
#endif

void split_row(const float* mag, const float* angle, int w, float* out) {
#if FT_HAVE_AVX2_PATH
  if (cpu_has_avx2_fma()) return split_row_avx2(mag, angle, w, out);
#endif
  split_row_scalar(mag, angle, w, out);
}

#if FT_HAVE_AVX2_PATH
FT_AVX512_WARNINGS_OFF
// sqrt(x) for x >= 0 and 1 / x for x > 0 to within a few float roundings:
// the 14-bit hardware estimates refined by one Newton step, a few instructions
// that pipeline (vsqrtps and vdivps on 16 floats issue one per several cycles).
FT_TARGET_AVX512 FT_ALWAYS_INLINE __m512 sqrt_512(__m512 x) {
  const __m512 r = _mm512_rsqrt14_ps(x);  // +inf at 0: masked out below
  const __m512 xr = _mm512_mul_ps(x, r);
  // sqrt(x) ~ x r (1.5 - 0.5 x r^2)
  const __m512 refined = _mm512_mul_ps(_mm512_mul_ps(xr, _mm512_set1_ps(0.5f)),
                                       _mm512_fnmadd_ps(xr, r, _mm512_set1_ps(3.0f)));
  return _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(x, _mm512_setzero_ps(), _CMP_GT_OQ), refined);
}

FT_TARGET_AVX512 FT_ALWAYS_INLINE __m512 reciprocal_512(__m512 x) {
  const __m512 r = _mm512_rcp14_ps(x);
  return _mm512_mul_ps(r, _mm512_fnmadd_ps(x, r, _mm512_set1_ps(2.0f)));  // r (2 - x r)
}

// The 8 bins of pixels 2p (low half) and 2p + 1 (high half) of a step: each
// bin o gets max(0, mag - mag * d), d the circular distance from the angle
// (in bins) to o, which is mag * max(0, 1 - d) as in split_row.
FT_TARGET_AVX512 FT_ALWAYS_INLINE __m512 pair_planes(__m512 angle, __m512 mag, int p) {
  const __m512 pair_bins = _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7);
  const __m512i pick = _mm512_add_epi32(_mm512_set1_epi32(2 * p),
                                        _mm512_setr_epi32(0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1));
  const __m512 m = _mm512_permutexvar_ps(pick, mag);
  __m512 d = _mm512_abs_ps(_mm512_sub_ps(_mm512_permutexvar_ps(pick, angle), pair_bins));
  d = _mm512_min_ps(d, _mm512_sub_ps(_mm512_set1_ps(static_cast<float>(kOrientationBins)), d));
  return _mm512_max_ps(_mm512_fnmadd_ps(m, d, m), _mm512_setzero_ps());
}

// gradient_row and split_row in one pass of 16 pixels per step, for AVX-512:
// the gradients and angles as in gradient_row_body (the same selects, as mask
// blends), then each pair of pixels' 8 bins as one 16-float register, from the
// pair's angle and magnitude spread over the register's two halves. Writes only
// the pixels [begin, end) (masked stores); reads the rows from begin - 1 to
// end + 16, like the AVX2 gradient loop.
FT_TARGET_AVX512 void planes_row_avx512(const float* up, const float* row, const float* down, int begin, int end,
                                        float* out) {
  const __m512 zero = _mm512_setzero_ps();
  const __m512 to_bins = _mm512_set1_ps(static_cast<float>(kOrientationBins) / kTwoPi);
  const __m512 half_pi = _mm512_set1_ps(1.57079637f), pi = _mm512_set1_ps(3.14159274f);
  const __m512 two_pi = _mm512_set1_ps(kTwoPi);
  for (int x0 = begin; x0 < end; x0 += 16) {
    const __m512 gx = _mm512_sub_ps(_mm512_loadu_ps(row + x0 + 1), _mm512_loadu_ps(row + x0 - 1));
    const __m512 gy = _mm512_sub_ps(_mm512_loadu_ps(down + x0), _mm512_loadu_ps(up + x0));
    const __m512 mag = sqrt_512(_mm512_fmadd_ps(gx, gx, _mm512_mul_ps(gy, gy)));
    const __m512 ax = _mm512_abs_ps(gx), ay = _mm512_abs_ps(gy);
    const __mmask16 steep = _mm512_cmp_ps_mask(ay, ax, _CMP_GT_OQ);
    const __m512 mx = _mm512_mask_blend_ps(steep, ax, ay), mn = _mm512_mask_blend_ps(steep, ay, ax);
    const __m512 a = _mm512_mul_ps(mn, reciprocal_512(_mm512_add_ps(mx, _mm512_set1_ps(1e-20f))));
    const __m512 s = _mm512_mul_ps(a, a);
    __m512 poly = _mm512_fmadd_ps(_mm512_set1_ps(-0.0464964749f), s, _mm512_set1_ps(0.15931422f));
    poly = _mm512_fmsub_ps(poly, s, _mm512_set1_ps(0.327622764f));
    __m512 r = _mm512_fmadd_ps(_mm512_mul_ps(poly, s), a, a);
    r = _mm512_mask_sub_ps(r, steep, half_pi, r);
    r = _mm512_mask_sub_ps(r, _mm512_cmp_ps_mask(gx, zero, _CMP_LT_OQ), pi, r);
    r = _mm512_mask_sub_ps(r, _mm512_cmp_ps_mask(gy, zero, _CMP_LT_OQ), two_pi, r);
    r = _mm512_mask_sub_ps(r, _mm512_cmp_ps_mask(r, two_pi, _CMP_GE_OQ), r, two_pi);
    const __m512 angle = _mm512_mul_ps(r, to_bins);
    float* dst = out + static_cast<size_t>(x0) * kOrientationBins;
    if (end - x0 >= 16) {
#pragma GCC unroll 8
      for (int p = 0; p < 8; ++p) _mm512_storeu_ps(dst + 16 * p, pair_planes(angle, mag, p));
    } else {
      const int pixels = end - x0;
      for (int p = 0; 2 * p < pixels; ++p)
        _mm512_mask_storeu_ps(dst + 16 * p, 2 * p + 2 <= pixels ? 0xffff : 0x00ff, pair_planes(angle, mag, p));
    }
  }
}
FT_AVX512_WARNINGS_ON
#endif

}  // namespace

float fast_angle(float y, float x) { return angle_of(y, x); }

void OrientationPlanes::compute(const cv::Mat& canvas) {
  CV_Assert(canvas.type() == CV_8UC1);
  const size_t stride = static_cast<size_t>(canvas.cols) + kCanvasPad;
  whole_canvas_.assign(static_cast<size_t>(canvas.rows) * stride, 0.0f);
  cv::Mat as_float(canvas.rows, canvas.cols, CV_32FC1, whole_canvas_.data(), stride * sizeof(float));
  canvas.convertTo(as_float, CV_32F);
  CanvasSpans all;
  all.cover(interior(canvas.cols, canvas.rows));
  // The rim is never read by describe_point; zero it so pixel() is defined everywhere.
  data_.assign(static_cast<size_t>(canvas.cols) * canvas.rows * kOrientationBins, 0.0f);
  compute(whole_canvas_.data(), stride, canvas.cols, canvas.rows, all);
}

void OrientationPlanes::compute(const float* canvas, size_t stride, int width, int height, const CanvasSpans& spans) {
  CV_Assert(stride >= static_cast<size_t>(width) + kCanvasPad);
  width_ = width;
  height_ = height;
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  if (data_.size() < pixels * kOrientationBins) data_.resize(pixels * kOrientationBins);
  magnitude_.resize(static_cast<size_t>(width) + kCanvasPad);
  angle_.resize(static_cast<size_t>(width) + kCanvasPad);
  float* __restrict mag = magnitude_.data();
  float* __restrict angle = angle_.data();
  const int last_row = std::min(height - 1, spans.rows());
#if FT_HAVE_AVX2_PATH
  const bool avx512 = cpu_has_avx512();
#endif
  for (int y = 1; y < last_row; ++y) {
    const float* row = canvas + static_cast<size_t>(y) * stride;
    float* out = &data_[static_cast<size_t>(y) * width * kOrientationBins];
    for (const Span* s = spans.begin(y); s != spans.end(y); ++s) {
      const int begin = std::max(s->begin, 1), end = std::min(s->end, width - 1);
      if (begin >= end) continue;
#if FT_HAVE_AVX2_PATH
      if (avx512) {
        planes_row_avx512(row - stride, row, row + stride, begin, end, out);
        continue;
      }
#endif
      gradient_row(row - stride, row, row + stride, begin, end, mag, angle);
      split_row(mag + begin, angle + begin, end - begin, out + static_cast<size_t>(begin) * kOrientationBins);
    }
  }
}

namespace {

FT_ALWAYS_INLINE bool scale_to_unit(float* d) {
  float sum = sum_of_squares(d);
  if (sum < 1e-12f) {
    std::fill(d, d + kDescriptorSize, 0.0f);
    return false;
  }
  float inv = 1.0f / std::sqrt(sum);
  for (int i = 0; i < kDescriptorSize; ++i) d[i] *= inv;
  return true;
}

FT_ALWAYS_INLINE void normalise_body(float* d, DescriptorNorm norm) {
  if (!scale_to_unit(d)) return;
  for (int i = 0; i < kDescriptorSize; ++i) d[i] = std::min(d[i], kDescriptorClip);
  if (norm == DescriptorNorm::kRootSift) {
    // The square roots of the clipped values v at unit L2 length: sqrt(v / sum v).
    // kSift's last step, rescaling v, would cancel here, so it is skipped (two
    // passes fewer). The values are >= 0 (weighted gradient magnitudes) and,
    // after the first step, some of them > 0.
    const float inv = 1.0f / sum_of_values(d);
    for (int i = 0; i < kDescriptorSize; ++i) d[i] = std::sqrt(d[i] * inv);
    return;
  }
  scale_to_unit(d);
}

// Which weights of a whole patch can be nonzero, for a cell size C known at
// compile time: the whole-patch binnings below (AVX2 and portable here, AVX-512
// further down) multiply-add only those.
template <int C>
struct WholePatch {
  // Whether the tent of cell j has weight at patch offset i (make_axis_weights'
  // tent > 0, with a margin: a weight that is exactly zero at a tent's foot
  // costs a multiply-add, one left out would cost accuracy).
  static constexpr bool weighs(int j, int i) {
    const double t = (i - 2.0 * C + 0.5) / C + 1.5 - j;
    return t > -1.0 - 1e-6 && t < 1.0 + 1e-6;
  }
  static constexpr bool pair_weighs(int j, int pair) { return weighs(j, 2 * pair) || weighs(j, 2 * pair + 1); }
};

#if defined(__GNUC__)
// A whole patch inside the canvas with cell C (the shipped models' 3 and 4), one
// pixel's 8 bins per register: two patch rows at a time (eight independent
// accumulator chains), every loop unrolled, and each pixel multiply-added only
// into the cell columns, each row only into the cell rows, whose weights can be
// nonzero. The histogram is in `out`, zeroed by the caller.
template <int C, int Column, int Pixel>
FT_ALWAYS_INLINE void pixel_into_column(const AxisWeights& w, const Bins8& v0, const Bins8& v1, Bins8 (&acc)[4][2]) {
  if constexpr (WholePatch<C>::weighs(Column, Pixel)) {
    const float weight = w.w[Column][Pixel];
    acc[Column][0] += weight * v0;
    acc[Column][1] += weight * v1;
  }
}

template <int C, int Pixel>
FT_ALWAYS_INLINE void pixel_of_two_rows(const AxisWeights& w, const float* row0, const float* row1,
                                        Bins8 (&acc)[4][2]) {
  Bins8 v0, v1;
  std::memcpy(&v0, row0 + Pixel * kOrientationBins, sizeof(v0));
  std::memcpy(&v1, row1 + Pixel * kOrientationBins, sizeof(v1));
  pixel_into_column<C, 0, Pixel>(w, v0, v1, acc);
  pixel_into_column<C, 1, Pixel>(w, v0, v1, acc);
  pixel_into_column<C, 2, Pixel>(w, v0, v1, acc);
  pixel_into_column<C, 3, Pixel>(w, v0, v1, acc);
}

template <int C, int Row, int Cy>
FT_ALWAYS_INLINE void spread_row_into(const AxisWeights& w, const Bins8 (&acc)[4][2], int q, float (*hist)[4][8]) {
  if constexpr (WholePatch<C>::weighs(Cy, Row))
    for (int cx = 0; cx < 4; ++cx) {
      Bins8 h;
      std::memcpy(&h, hist[Cy][cx], sizeof(h));
      h += w.w[Cy][Row] * acc[cx][q];
      std::memcpy(hist[Cy][cx], &h, sizeof(h));
    }
}

template <int C, int Block, int... Pixels>
FT_ALWAYS_INLINE void two_rows_whole_generic(const OrientationPlanes& planes, int x0, int y0, const AxisWeights& w,
                                             float (*hist)[4][8], std::integer_sequence<int, Pixels...>) {
  const float* row0 = planes.pixel(x0, y0 + 2 * Block);
  const float* row1 = planes.pixel(x0, y0 + 2 * Block + 1);
  Bins8 acc[4][2] = {};
  (pixel_of_two_rows<C, Pixels>(w, row0, row1, acc), ...);
  spread_row_into<C, 2 * Block, 0>(w, acc, 0, hist), spread_row_into<C, 2 * Block, 1>(w, acc, 0, hist);
  spread_row_into<C, 2 * Block, 2>(w, acc, 0, hist), spread_row_into<C, 2 * Block, 3>(w, acc, 0, hist);
  spread_row_into<C, 2 * Block + 1, 0>(w, acc, 1, hist), spread_row_into<C, 2 * Block + 1, 1>(w, acc, 1, hist);
  spread_row_into<C, 2 * Block + 1, 2>(w, acc, 1, hist), spread_row_into<C, 2 * Block + 1, 3>(w, acc, 1, hist);
}

template <int C, int... Blocks>
FT_ALWAYS_INLINE void whole_patch_generic(const OrientationPlanes& planes, int x0, int y0, const AxisWeights& w,
                                          float (*hist)[4][8], std::integer_sequence<int, Blocks...>) {
  (two_rows_whole_generic<C, Blocks>(planes, x0, y0, w, hist, std::make_integer_sequence<int, 4 * C>{}), ...);
}
#endif

// The patch's histogram (not yet normalised) into `out`.
FT_ALWAYS_INLINE void bin_body(const OrientationPlanes& planes, int corner_x, int corner_y, int cell, float* out) {
  const AxisWeights& w = axis_weights(cell);
  const int side = 4 * cell;
  const int x0 = corner_x + 1 - 2 * cell, y0 = corner_y + 1 - 2 * cell;
  // Only the rows/columns inside the canvas interior carry gradients.
  const int i_begin = std::max(0, 1 - x0), i_end = std::min(side, planes.width() - 1 - x0);
  const int r_begin = std::max(0, 1 - y0), r_end = std::min(side, planes.height() - 1 - y0);
  // The histogram is built in place in `out`: layout (cy * 4 + cx) * 8 + bin.
  std::fill(out, out + kDescriptorSize, 0.0f);
  auto hist = reinterpret_cast<float (*)[4][kOrientationBins]>(out);
#if defined(__GNUC__)
  const bool whole = i_begin == 0 && i_end == side && r_begin == 0 && r_end == side;
  if (whole && cell == 3) return whole_patch_generic<3>(planes, x0, y0, w, hist, std::make_integer_sequence<int, 6>{});
  if (whole && cell == 4) return whole_patch_generic<4>(planes, x0, y0, w, hist, std::make_integer_sequence<int, 8>{});
#endif
  // Each row's sum for each cell column, then spread over the cell rows the row
  // belongs to; four rows at a time while there are four.
  int r = r_begin;
  for (; r + 4 <= r_end; r += 4) {
    const float* rows[4];
    for (int q = 0; q < 4; ++q) rows[q] = planes.pixel(x0, y0 + r + q);
    float sums[4][4][kOrientationBins];
    four_rows_cell_sums(rows, w.w, w.segment_begin, i_begin, i_end, sums);
    for (int q = 0; q < 4; ++q) spread_row_sums(w, r + q, sums[q], hist);
  }
  for (; r < r_end; ++r) {
    float sums[4][kOrientationBins];
    row_cell_sums(planes.pixel(x0, y0 + r), w.w, i_begin, i_end, sums);
    spread_row_sums(w, r, sums, hist);
  }
}

// All patches binned, then all normalised: each normalisation is a short chain
// of dependent sums, square roots and divisions, and back to back the CPU can
// overlap several.
FT_ALWAYS_INLINE void describe_points_body(const OrientationPlanes& planes, const int* corner_x, const int* corner_y,
                                           int count, int cell, float* out, DescriptorNorm norm) {
  for (int i = 0; i < count; ++i)
    bin_body(planes, corner_x[i], corner_y[i], cell, out + static_cast<size_t>(i) * kDescriptorSize);
  for (int i = 0; i < count; ++i) normalise_body(out + static_cast<size_t>(i) * kDescriptorSize, norm);
}

#if FT_HAVE_AVX2_PATH
FT_TARGET_AVX2 void describe_points_avx2(const OrientationPlanes& planes, const int* corner_x, const int* corner_y,
                                         int count, int cell, float* out, DescriptorNorm norm) {
  describe_points_body(planes, corner_x, corner_y, count, cell, out, norm);
}
#endif

#if FT_HAVE_AVX2_PATH
FT_AVX512_WARNINGS_OFF
// The AVX-512 loops: two pixels' 8 bins in one 16-float register, so each
// multiply-add, load and store covers two pixels, and the per-pixel weights
// come as one 16-float load from a table that repeats each weight 8 times.

// rep[cx][i] = the weight of patch offset i in cell column cx, 8 times; one row
// more than the patch so a pair load at the last offset reads a zero weight.
struct RepeatedAxisWeights {
  alignas(64) float rep[4][4 * kMaxCell + 1][kOrientationBins];
};

const RepeatedAxisWeights& repeated_axis_weights(int cell) {
  static const std::array<RepeatedAxisWeights, kMaxCell + 1>* table = [] {
    auto* t = new std::array<RepeatedAxisWeights, kMaxCell + 1>{};  // 140 KB: built on the AVX-512 path only
    for (int c = 1; c <= kMaxCell; ++c) {
      const AxisWeights& w = axis_weights(c);
      for (int cx = 0; cx < 4; ++cx)
        for (int i = 0; i < 4 * c; ++i) std::fill_n((*t)[c].rep[cx][i], kOrientationBins, w.w[cx][i]);
    }
    return t;
  }();
  return (*table)[cell];
}

struct FourRows512 {
  __m512 r0, r1, r2, r3;
};

FT_TARGET_AVX512 FT_ALWAYS_INLINE void clear(FourRows512& a) {
  a.r0 = a.r1 = a.r2 = a.r3 = _mm512_setzero_ps();
}

// Pixels i and i + 1 of four rows (v0..v3), weighted into cell columns K - 1
// (left) and K (right).
template <int K>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void add_pair_512(const RepeatedAxisWeights& w, int i, __m512 v0, __m512 v1,
                                                    __m512 v2, __m512 v3, FourRows512& left, FourRows512& right) {
  if constexpr (K >= 1) {
    const __m512 wl = _mm512_loadu_ps(w.rep[K - 1][i]);
    left.r0 = _mm512_fmadd_ps(wl, v0, left.r0), left.r1 = _mm512_fmadd_ps(wl, v1, left.r1);
    left.r2 = _mm512_fmadd_ps(wl, v2, left.r2), left.r3 = _mm512_fmadd_ps(wl, v3, left.r3);
  }
  if constexpr (K <= 3) {
    const __m512 wr = _mm512_loadu_ps(w.rep[K][i]);
    right.r0 = _mm512_fmadd_ps(wr, v0, right.r0), right.r1 = _mm512_fmadd_ps(wr, v1, right.r1);
    right.r2 = _mm512_fmadd_ps(wr, v2, right.r2), right.r3 = _mm512_fmadd_ps(wr, v3, right.r3);
  }
}

// segment_of_four_rows with pixels i and i + 1 in one register; an odd last
// pixel is loaded alone (the other half masked to zero, so nothing past the
// segment is read).
template <int K>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void segment_of_four_rows_512(const float* const* rows,
                                                                const RepeatedAxisWeights& w, int begin, int end,
                                                                FourRows512& left, FourRows512& right) {
  const float *p0 = rows[0], *p1 = rows[1], *p2 = rows[2], *p3 = rows[3];
  int i = begin;
  for (; i + 2 <= end; i += 2) {
    const size_t at = static_cast<size_t>(i) * kOrientationBins;
    add_pair_512<K>(w, i, _mm512_loadu_ps(p0 + at), _mm512_loadu_ps(p1 + at), _mm512_loadu_ps(p2 + at),
                    _mm512_loadu_ps(p3 + at), left, right);
  }
  if (i < end) {
    const size_t at = static_cast<size_t>(i) * kOrientationBins;
    const __mmask16 one = 0x00ff;
    add_pair_512<K>(w, i, _mm512_maskz_loadu_ps(one, p0 + at), _mm512_maskz_loadu_ps(one, p1 + at),
                    _mm512_maskz_loadu_ps(one, p2 + at), _mm512_maskz_loadu_ps(one, p3 + at), left, right);
  }
}

// The histogram in registers: hist[cy][pair] holds cell row cy, cell columns
// 2 * pair and 2 * pair + 1 (16 floats, the layout of the output).
struct Histogram512 {
  __m512 h[4][2];
};

// Two columns' accumulators of one row (each: two pixels' halves) folded into
// one register: column A's 8 bins in the low half, column B's in the high half.
FT_TARGET_AVX512 FT_ALWAYS_INLINE __m512 fold_pair(__m512 a, __m512 b) {
  const __m512 low_halves = _mm512_shuffle_f32x4(a, b, 0x44), high_halves = _mm512_shuffle_f32x4(a, b, 0xee);
  return _mm512_add_ps(low_halves, high_halves);
}

// Spreads the column pair's sums of the four rows r .. r + 3 over the cell
// rows with their row weights (zero outside a cell row's tent): all in registers.
// (Through memory, each 16-float reload of two 8-bin stores cannot be forwarded
// from them; keeping the sums in registers made detection mode 9% faster.)
template <int Pair>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void spread_pair(const AxisWeights& w, int r, const FourRows512& a,
                                                   const FourRows512& b, Histogram512& hist) {
  const __m512 s[4] = {fold_pair(a.r0, b.r0), fold_pair(a.r1, b.r1), fold_pair(a.r2, b.r2), fold_pair(a.r3, b.r3)};
#pragma GCC unroll 4
  for (int q = 0; q < 4; ++q)
#pragma GCC unroll 4
    for (int cy = 0; cy < 4; ++cy)
      hist.h[cy][Pair] = _mm512_fmadd_ps(_mm512_set1_ps(w.w[cy][r + q]), s[q], hist.h[cy][Pair]);
}

// Patch rows r .. r + 3 into the histogram: the four cell columns' sums by
// segments (column K - 1 and K in segment K), each pair spread as soon as both
// its columns are complete.
FT_TARGET_AVX512 FT_ALWAYS_INLINE void four_rows_512(const float* const* rows, const AxisWeights& w,
                                                     const RepeatedAxisWeights& rep, int r, int begin, int end,
                                                     Histogram512& hist) {
  auto lo = [&](int k) { return std::max(w.segment_begin[k], begin); };
  auto hi = [&](int k) { return std::min(w.segment_begin[k + 1], end); };
  FourRows512 c0, c1, c2, c3;
  clear(c0), clear(c1), clear(c2), clear(c3);
  segment_of_four_rows_512<0>(rows, rep, lo(0), hi(0), c3, c0);  // (no left column: c3 untouched)
  segment_of_four_rows_512<1>(rows, rep, lo(1), hi(1), c0, c1);
  segment_of_four_rows_512<2>(rows, rep, lo(2), hi(2), c1, c2);
  spread_pair<0>(w, r, c0, c1, hist);
  segment_of_four_rows_512<3>(rows, rep, lo(3), hi(3), c2, c3);
  segment_of_four_rows_512<4>(rows, rep, lo(4), hi(4), c3, c0);  // (no right column: c0 untouched)
  spread_pair<1>(w, r, c2, c3, hist);
}

// One patch row through the generic loops, into the histogram in memory (the
// patch rows the blocks of four leave over at the canvas border).
FT_TARGET_AVX512 FT_ALWAYS_INLINE void one_row_512(const OrientationPlanes& planes, const AxisWeights& w, int x0,
                                                   int y, int r, int begin, int end, float* out) {
  float sums[4][kOrientationBins];
  row_cell_sums(planes.pixel(x0, y), w.w, begin, end, sums);
  spread_row_sums(w, r, sums, reinterpret_cast<float (*)[4][kOrientationBins]>(out));
}

FT_TARGET_AVX512 FT_ALWAYS_INLINE float sum_of_squares_512(const __m512 (&v)[8]) {
  __m512 a = _mm512_mul_ps(v[0], v[0]), b = _mm512_mul_ps(v[1], v[1]);
  for (int k = 2; k < 8; k += 2) a = _mm512_fmadd_ps(v[k], v[k], a), b = _mm512_fmadd_ps(v[k + 1], v[k + 1], b);
  return _mm512_reduce_add_ps(_mm512_add_ps(a, b));
}

// normalise_body on the 128 values in registers, one load and one store of
// each (the generic version makes a pass over memory per step).
FT_TARGET_AVX512 FT_ALWAYS_INLINE void normalise_512(float* d, DescriptorNorm norm) {
  __m512 v[8];
  for (int k = 0; k < 8; ++k) v[k] = _mm512_loadu_ps(d + 16 * k);
  const float sum = sum_of_squares_512(v);
  if (sum < 1e-12f) {
    std::fill(d, d + kDescriptorSize, 0.0f);
    return;
  }
  const __m512 inv = _mm512_set1_ps(1.0f / std::sqrt(sum)), clip = _mm512_set1_ps(kDescriptorClip);
  for (int k = 0; k < 8; ++k) v[k] = _mm512_min_ps(_mm512_mul_ps(v[k], inv), clip);
  if (norm == DescriptorNorm::kRootSift) {
    // As in normalise_body: sqrt(v / sum v), the values >= 0 and some > 0.
    __m512 a = _mm512_add_ps(v[0], v[1]), b = _mm512_add_ps(v[2], v[3]);
    a = _mm512_add_ps(a, _mm512_add_ps(v[4], v[5])), b = _mm512_add_ps(b, _mm512_add_ps(v[6], v[7]));
    const __m512 inv_sum = _mm512_set1_ps(1.0f / _mm512_reduce_add_ps(_mm512_add_ps(a, b)));
    for (int k = 0; k < 8; ++k) _mm512_storeu_ps(d + 16 * k, sqrt_512(_mm512_mul_ps(v[k], inv_sum)));
    return;
  }
  const float clipped = sum_of_squares_512(v);
  const __m512 rescale = _mm512_set1_ps(clipped < 1e-12f ? 0.0f : 1.0f / std::sqrt(clipped));
  for (int k = 0; k < 8; ++k) _mm512_storeu_ps(d + 16 * k, _mm512_mul_ps(v[k], rescale));
}

FT_TARGET_AVX512 FT_ALWAYS_INLINE void store_histogram(const Histogram512& hist, float* out) {
  for (int cy = 0; cy < 4; ++cy) {
    _mm512_storeu_ps(out + cy * 32, hist.h[cy][0]);
    _mm512_storeu_ps(out + cy * 32 + 16, hist.h[cy][1]);
  }
}

// A whole patch inside the canvas, for a cell size C known at compile time
// (the shipped models' 3 and 4): every loop unrolled, and each pixel pair
// multiply-added only into the cell columns, and each patch row only into the
// cell rows, where a weight can be nonzero (WholePatch, at compile time), two
// patch rows at a time. With describe_points() below it took detection mode from
// 0.224 to 0.219 ms (bench/landmarks/landmarks_timing_builds.sh, commit f7dd844).

struct TwoRows512 {
  __m512 r0, r1;
};

template <int C, int Pair, int Column>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void pair_into_column(const RepeatedAxisWeights& rep, __m512 v0, __m512 v1,
                                                        TwoRows512& acc) {
  if constexpr (WholePatch<C>::pair_weighs(Column, Pair)) {
    const __m512 weight = _mm512_loadu_ps(rep.rep[Column][2 * Pair]);
    acc.r0 = _mm512_fmadd_ps(weight, v0, acc.r0);
    acc.r1 = _mm512_fmadd_ps(weight, v1, acc.r1);
  }
}

template <int C, int Pair>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void pair_of_two_rows(const float* row0, const float* row1,
                                                        const RepeatedAxisWeights& rep, TwoRows512& c0,
                                                        TwoRows512& c1, TwoRows512& c2, TwoRows512& c3) {
  const __m512 v0 = _mm512_loadu_ps(row0 + 2 * Pair * kOrientationBins);
  const __m512 v1 = _mm512_loadu_ps(row1 + 2 * Pair * kOrientationBins);
  pair_into_column<C, Pair, 0>(rep, v0, v1, c0);
  pair_into_column<C, Pair, 1>(rep, v0, v1, c1);
  pair_into_column<C, Pair, 2>(rep, v0, v1, c2);
  pair_into_column<C, Pair, 3>(rep, v0, v1, c3);
}

template <int C, int Row, int Cy>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void spread_into(const AxisWeights& w, __m512 s01, __m512 s23, Histogram512& hist) {
  if constexpr (WholePatch<C>::weighs(Cy, Row)) {
    const __m512 weight = _mm512_set1_ps(w.w[Cy][Row]);
    hist.h[Cy][0] = _mm512_fmadd_ps(weight, s01, hist.h[Cy][0]);
    hist.h[Cy][1] = _mm512_fmadd_ps(weight, s23, hist.h[Cy][1]);
  }
}

template <int C, int Row>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void spread_row(const AxisWeights& w, __m512 s01, __m512 s23, Histogram512& hist) {
  spread_into<C, Row, 0>(w, s01, s23, hist);
  spread_into<C, Row, 1>(w, s01, s23, hist);
  spread_into<C, Row, 2>(w, s01, s23, hist);
  spread_into<C, Row, 3>(w, s01, s23, hist);
}

template <int C, int Block, int... Pairs>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void two_rows_whole(const OrientationPlanes& planes, int x0, int y0,
                                                      const AxisWeights& w, const RepeatedAxisWeights& rep,
                                                      Histogram512& hist, std::integer_sequence<int, Pairs...>) {
  const float* row0 = planes.pixel(x0, y0 + 2 * Block);
  const float* row1 = planes.pixel(x0, y0 + 2 * Block + 1);
  const __m512 zero = _mm512_setzero_ps();
  TwoRows512 c0{zero, zero}, c1{zero, zero}, c2{zero, zero}, c3{zero, zero};
  (pair_of_two_rows<C, Pairs>(row0, row1, rep, c0, c1, c2, c3), ...);
  spread_row<C, 2 * Block>(w, fold_pair(c0.r0, c1.r0), fold_pair(c2.r0, c3.r0), hist);
  spread_row<C, 2 * Block + 1>(w, fold_pair(c0.r1, c1.r1), fold_pair(c2.r1, c3.r1), hist);
}

template <int C, int... Blocks>
FT_TARGET_AVX512 FT_ALWAYS_INLINE void whole_patch(const OrientationPlanes& planes, int x0, int y0,
                                                   const AxisWeights& w, const RepeatedAxisWeights& rep,
                                                   Histogram512& hist, std::integer_sequence<int, Blocks...>) {
  (two_rows_whole<C, Blocks>(planes, x0, y0, w, rep, hist, std::make_integer_sequence<int, 2 * C>{}), ...);
}

FT_TARGET_AVX512 FT_ALWAYS_INLINE void bin_avx512(const OrientationPlanes& planes, int corner_x, int corner_y,
                                                  int cell, float* out) {
  const AxisWeights& w = axis_weights(cell);
  const RepeatedAxisWeights& rep = repeated_axis_weights(cell);
  const int side = 4 * cell;
  const int x0 = corner_x + 1 - 2 * cell, y0 = corner_y + 1 - 2 * cell;
  const int i_begin = std::max(0, 1 - x0), i_end = std::min(side, planes.width() - 1 - x0);
  const int r_begin = std::max(0, 1 - y0), r_end = std::min(side, planes.height() - 1 - y0);
  Histogram512 hist;
  for (auto& row : hist.h) row[0] = row[1] = _mm512_setzero_ps();
  const bool whole = i_begin == 0 && i_end == side && r_begin == 0 && r_end == side;
  if (whole && cell == 3) {
    whole_patch<3>(planes, x0, y0, w, rep, hist, std::make_integer_sequence<int, 2 * 3>{});
    return store_histogram(hist, out);
  }
  if (whole && cell == 4) {
    whole_patch<4>(planes, x0, y0, w, rep, hist, std::make_integer_sequence<int, 2 * 4>{});
    return store_histogram(hist, out);
  }
  int r = r_begin;
  for (; r + 4 <= r_end; r += 4) {
    const float* rows[4];
    for (int q = 0; q < 4; ++q) rows[q] = planes.pixel(x0, y0 + r + q);
    four_rows_512(rows, w, rep, r, i_begin, i_end, hist);
  }
  store_histogram(hist, out);
  for (; r < r_end; ++r) one_row_512(planes, w, x0, y0 + r, r, i_begin, i_end, out);
}

FT_TARGET_AVX512 void describe_points_avx512(const OrientationPlanes& planes, const int* corner_x,
                                             const int* corner_y, int count, int cell, float* out,
                                             DescriptorNorm norm) {
  for (int i = 0; i < count; ++i)
    bin_avx512(planes, corner_x[i], corner_y[i], cell, out + static_cast<size_t>(i) * kDescriptorSize);
  for (int i = 0; i < count; ++i) normalise_512(out + static_cast<size_t>(i) * kDescriptorSize, norm);
}
FT_AVX512_WARNINGS_ON
#endif

}  // namespace

void describe_points(const OrientationPlanes& planes, const int* corner_x, const int* corner_y, int count, int cell,
                     float* out, DescriptorNorm norm) {
#if FT_HAVE_AVX2_PATH
  if (cpu_has_avx512()) return describe_points_avx512(planes, corner_x, corner_y, count, cell, out, norm);
  if (cpu_has_avx2_fma()) return describe_points_avx2(planes, corner_x, corner_y, count, cell, out, norm);
#endif
  describe_points_body(planes, corner_x, corner_y, count, cell, out, norm);
}

void describe_point(const OrientationPlanes& planes, int corner_x, int corner_y, int cell, float* out,
                    DescriptorNorm norm) {
  describe_points(planes, &corner_x, &corner_y, 1, cell, out, norm);
}

void normalise_descriptor(float* d, DescriptorNorm norm) { normalise_body(d, norm); }

}  // namespace ft
