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
// each of the 4 cells, and the span of offsets where each cell's weight is not
// zero. Depends only on the cell size.
struct AxisWeights {
  float w[4][4 * kMaxCell];
  int begin[4], end[4];
};

AxisWeights make_axis_weights(int cell) {
  AxisWeights a{};
  const float c = static_cast<float>(cell);
  const float sigma = 2.0f * c;
  for (int j = 0; j < 4; ++j) {
    a.begin[j] = 4 * cell;
    a.end[j] = 0;
    for (int i = 0; i < 4 * cell; ++i) {
      float u = static_cast<float>(i) - 2.0f * c + 0.5f;  // pixel centre relative to the patch centre
      float g = std::exp(-u * u / (2.0f * sigma * sigma));
      float tent = std::max(0.0f, 1.0f - std::fabs(u / c + 1.5f - static_cast<float>(j)));  // cell j centred at j
      a.w[j][i] = g * tent;
      if (tent > 0.0f) {
        a.begin[j] = std::min(a.begin[j], i);
        a.end[j] = i + 1;
      }
    }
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

// acc = sum over i in [begin, end) of weights[i] * the 8 bins of pixel i.
FT_ALWAYS_INLINE void weighted_sum8(const float* rows, const float* weights, int begin, int end, float* acc) {
  Bins8 a = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int i = begin; i < end; ++i) {
    Bins8 b;
    std::memcpy(&b, rows + static_cast<size_t>(i) * kOrientationBins, sizeof(b));
    a += weights[i] * b;
  }
  std::memcpy(acc, &a, sizeof(a));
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
#else
FT_ALWAYS_INLINE void add_scaled8(float* acc, const float* v, float w) {
  for (int o = 0; o < kOrientationBins; ++o) acc[o] += w * v[o];
}

FT_ALWAYS_INLINE float sum_of_squares(const float* d) {
  float s = 0.0f;
  for (int i = 0; i < kDescriptorSize; ++i) s += d[i] * d[i];
  return s;
}

FT_ALWAYS_INLINE void weighted_sum8(const float* rows, const float* weights, int begin, int end, float* acc) {
  float a[kOrientationBins] = {};
  for (int i = begin; i < end; ++i) add_scaled8(a, rows + static_cast<size_t>(i) * kOrientationBins, weights[i]);
  std::copy(a, a + kOrientationBins, acc);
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

// Gradient magnitude and angle (in bins) of one canvas row (branch-free, vectorised).
FT_ALWAYS_INLINE void gradient_row_body(const uint8_t* __restrict up, const uint8_t* __restrict row, const uint8_t* __restrict down,
                  int w, float* __restrict mag, float* __restrict angle) {
  const float to_bins = static_cast<float>(kOrientationBins) / kTwoPi;
  for (int x = 1; x + 1 < w; ++x) {
    float gx = static_cast<float>(row[x + 1]) - static_cast<float>(row[x - 1]);
    float gy = static_cast<float>(down[x]) - static_cast<float>(up[x]);
    mag[x] = std::sqrt(gx * gx + gy * gy);
    angle[x] = angle_of(gy, gx) * to_bins;
  }
}

#if FT_HAVE_AVX2_PATH
FT_TARGET_AVX2 void gradient_row_avx2(const uint8_t* up, const uint8_t* row, const uint8_t* down, int w, float* mag,
                                      float* angle) {
  gradient_row_body(up, row, down, w, mag, angle);
}
#endif

void gradient_row(const uint8_t* up, const uint8_t* row, const uint8_t* down, int w, float* mag, float* angle) {
#if FT_HAVE_AVX2_PATH
  if (cpu_has_avx2_fma()) return gradient_row_avx2(up, row, down, w, mag, angle);
#endif
  gradient_row_body(up, row, down, w, mag, angle);
}

}  // namespace

float fast_angle(float y, float x) { return angle_of(y, x); }

void OrientationPlanes::compute(const cv::Mat& canvas) {
  CV_Assert(canvas.type() == CV_8UC1);
  width_ = canvas.cols;
  height_ = canvas.rows;
  const int w = width_;  // a local: the stores below must not be thought to alias it
  data_.resize(static_cast<size_t>(w) * height_ * kOrientationBins);
  magnitude_.resize(static_cast<size_t>(w));
  angle_.resize(static_cast<size_t>(w));
  const size_t row_floats = static_cast<size_t>(w) * kOrientationBins;
  // The 1-pixel rim has no central difference: zero magnitude.
  std::fill_n(data_.begin(), row_floats, 0.0f);
  if (height_ > 1) std::fill_n(data_.begin() + static_cast<std::ptrdiff_t>((height_ - 1) * row_floats), row_floats, 0.0f);
  float* __restrict mag = magnitude_.data();
  float* __restrict angle = angle_.data();
  for (int y = 1; y + 1 < height_; ++y) {
    gradient_row(canvas.ptr<uint8_t>(y - 1), canvas.ptr<uint8_t>(y), canvas.ptr<uint8_t>(y + 1), w, mag, angle);
    mag[0] = mag[w - 1] = 0.0f;
    angle[0] = angle[w - 1] = 0.0f;
    float* out = &data_[static_cast<size_t>(y) * row_floats];
    std::fill_n(out, row_floats, 0.0f);
    for (int x = 0; x < w; ++x) {
      float b = angle[x];
      int b0 = static_cast<int>(b);
      float f = b - static_cast<float>(b0);
      float* px = out + static_cast<size_t>(x) * kOrientationBins;
      px[b0 & (kOrientationBins - 1)] += mag[x] - mag[x] * f;
      px[(b0 + 1) & (kOrientationBins - 1)] += mag[x] * f;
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

FT_ALWAYS_INLINE void normalise_body(float* d) {
  if (!scale_to_unit(d)) return;
  for (int i = 0; i < kDescriptorSize; ++i) d[i] = std::min(d[i], kDescriptorClip);
  scale_to_unit(d);
}

FT_ALWAYS_INLINE void describe_body(const OrientationPlanes& planes, int corner_x, int corner_y, int cell, float* out) {
  const AxisWeights& w = axis_weights(cell);
  const int side = 4 * cell;
  const int x0 = corner_x + 1 - 2 * cell, y0 = corner_y + 1 - 2 * cell;
  // Only the rows/columns inside the canvas interior carry gradients.
  const int i_begin = std::max(0, 1 - x0), i_end = std::min(side, planes.width() - 1 - x0);
  const int r_begin = std::max(0, 1 - y0), r_end = std::min(side, planes.height() - 1 - y0);
  float hist[4][4][kOrientationBins] = {};
  for (int r = r_begin; r < r_end; ++r) {
    const float* row = planes.pixel(x0, y0 + r);
    // Cell column cx collects its span of the row with one fixed 8-bin
    // accumulator: a plain vectorised weighted sum, then spread over the rows.
    for (int cx = 0; cx < 4; ++cx) {
      float acc[kOrientationBins];
      weighted_sum8(row, w.w[cx], std::max(i_begin, w.begin[cx]), std::min(i_end, w.end[cx]), acc);
      for (int cy = 0; cy < 4; ++cy)
        if (w.w[cy][r] != 0.0f) add_scaled8(hist[cy][cx], acc, w.w[cy][r]);
    }
  }
  std::copy(&hist[0][0][0], &hist[0][0][0] + kDescriptorSize, out);
  normalise_body(out);
}

#if FT_HAVE_AVX2_PATH
FT_TARGET_AVX2 void describe_avx2(const OrientationPlanes& planes, int corner_x, int corner_y, int cell, float* out) {
  describe_body(planes, corner_x, corner_y, cell, out);
}
#endif

}  // namespace

void describe_point(const OrientationPlanes& planes, int corner_x, int corner_y, int cell, float* out) {
#if FT_HAVE_AVX2_PATH
  if (cpu_has_avx2_fma()) return describe_avx2(planes, corner_x, corner_y, cell, out);
#endif
  describe_body(planes, corner_x, corner_y, cell, out);
}

void normalise_descriptor(float* d) { normalise_body(d); }

}  // namespace ft
