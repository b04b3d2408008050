#include "landmarks/descriptor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "landmarks/hot_loops.h"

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
  for (int y = 1; y < last_row; ++y) {
    const float* row = canvas + static_cast<size_t>(y) * stride;
    float* out = &data_[static_cast<size_t>(y) * width * kOrientationBins];
    for (const Span* s = spans.begin(y); s != spans.end(y); ++s) {
      const int begin = std::max(s->begin, 1), end = std::min(s->end, width - 1);
      if (begin >= end) continue;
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

FT_ALWAYS_INLINE void describe_body(const OrientationPlanes& planes, int corner_x, int corner_y, int cell, float* out,
                                    DescriptorNorm norm) {
  const AxisWeights& w = axis_weights(cell);
  const int side = 4 * cell;
  const int x0 = corner_x + 1 - 2 * cell, y0 = corner_y + 1 - 2 * cell;
  // Only the rows/columns inside the canvas interior carry gradients.
  const int i_begin = std::max(0, 1 - x0), i_end = std::min(side, planes.width() - 1 - x0);
  const int r_begin = std::max(0, 1 - y0), r_end = std::min(side, planes.height() - 1 - y0);
  // The histogram is built in place in `out`: layout (cy * 4 + cx) * 8 + bin.
  std::fill(out, out + kDescriptorSize, 0.0f);
  auto hist = reinterpret_cast<float (*)[4][kOrientationBins]>(out);
  // Each row's sum for each cell column, then spread over the cell rows the row
  // belongs to (separable weights); four rows at a time while there are four.
  auto spread = [&](int r, const float (*sums)[kOrientationBins]) {
    for (int cy = 0; cy < 4; ++cy)
      if (w.w[cy][r] != 0.0f)
        for (int cx = 0; cx < 4; ++cx) add_scaled8(hist[cy][cx], sums[cx], w.w[cy][r]);
  };
  int r = r_begin;
  for (; r + 4 <= r_end; r += 4) {
    const float* rows[4];
    for (int q = 0; q < 4; ++q) rows[q] = planes.pixel(x0, y0 + r + q);
    float sums[4][4][kOrientationBins];
    four_rows_cell_sums(rows, w.w, w.segment_begin, i_begin, i_end, sums);
    for (int q = 0; q < 4; ++q) spread(r + q, sums[q]);
  }
  for (; r < r_end; ++r) {
    float sums[4][kOrientationBins];
    row_cell_sums(planes.pixel(x0, y0 + r), w.w, i_begin, i_end, sums);
    spread(r, sums);
  }
  normalise_body(out, norm);
}

#if FT_HAVE_AVX2_PATH
FT_TARGET_AVX2 void describe_avx2(const OrientationPlanes& planes, int corner_x, int corner_y, int cell, float* out,
                                  DescriptorNorm norm) {
  describe_body(planes, corner_x, corner_y, cell, out, norm);
}
#endif

}  // namespace

void describe_point(const OrientationPlanes& planes, int corner_x, int corner_y, int cell, float* out,
                    DescriptorNorm norm) {
#if FT_HAVE_AVX2_PATH
  if (cpu_has_avx2_fma()) return describe_avx2(planes, corner_x, corner_y, cell, out, norm);
#endif
  describe_body(planes, corner_x, corner_y, cell, out, norm);
}

void normalise_descriptor(float* d, DescriptorNorm norm) { normalise_body(d, norm); }

}  // namespace ft
