#include "landmarks/canvas_warp.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "landmarks/hot_loops.h"

#if FT_HAVE_AVX2_PATH
#include <immintrin.h>
#endif

namespace ft {

namespace {

// Bits of pixels [begin, end) within the 64-pixel word that starts at pixel `base`.
uint64_t bits_between(int begin, int end, int base) {
  const int lo = std::clamp(begin - base, 0, 64), hi = std::clamp(end - base, 0, 64);
  if (lo >= hi) return 0;
  const uint64_t upto_hi = hi == 64 ? ~uint64_t{0} : (uint64_t{1} << hi) - 1;
  return upto_hi & ~((uint64_t{1} << lo) - 1);
}

int lowest_set_bit(uint64_t v) {  // v != 0
#if defined(__GNUC__)
  return __builtin_ctzll(v);
#else
  int n = 0;
  while (!(v & 1)) v >>= 1, ++n;
  return n;
#endif
}

}  // namespace

// Appends the runs of set bits of one row as spans (runs may cross words): the
// bits where the row changes value (w XOR w shifted by one) are the runs'
// starts and ends, alternately, one count-trailing-zeros each.
FT_ALWAYS_INLINE void CanvasSpans::append_runs(const uint64_t* row, int words) {
  bool open = false;
  uint64_t carry = 0;  // the bit before this word's first
  for (int k = 0; k < words; ++k) {
    const uint64_t w = row[k];
    uint64_t edges = w ^ ((w << 1) | carry);
    carry = w >> 63;
    while (edges != 0) {
      const int at = 64 * k + lowest_set_bit(edges);
      edges &= edges - 1;
      if (open)
        spans_.back().end = at;
      else
        spans_.push_back({at, at});
      open = !open;
    }
  }
  if (open) spans_.back().end = 64 * words;
}

void CanvasSpans::build(const int* corner_x, const int* corner_y, int count, int half, const cv::Rect& clip) {
  // Each row as a bit set of its covered pixels: the squares are OR-ed in with
  // no data-dependent branches (a per-row merge of the sorted squares had cost
  // as much as the warp), then each row's runs of ones are read off.
  const int rows = std::max(0, clip.y + clip.height);
  const int words = (std::max(0, clip.x + clip.width) + 63) / 64;
  bits_.assign(static_cast<size_t>(rows) * words, 0);
  mask_.assign(static_cast<size_t>(words), 0);
  for (int i = 0; i < count; ++i) {
    cv::Rect r = cv::Rect(corner_x[i] - half + 1, corner_y[i] - half + 1, 2 * half, 2 * half) & clip;
    if (r.empty()) continue;
    // Only the words the square touches: one or two up to 64 pixels wide (every
    // cell up to 16), with the masks in registers; wider squares word by word.
    const int k0 = r.x / 64, k1 = (r.x + r.width - 1) / 64;
    uint64_t* row = bits_.data() + static_cast<size_t>(r.y) * words + k0;
    if (k1 - k0 <= 1) {
      const uint64_t first = bits_between(r.x, r.x + r.width, 64 * k0);
      const uint64_t second = k1 > k0 ? bits_between(r.x, r.x + r.width, 64 * k1) : 0;
      for (int y = 0; y < r.height; ++y, row += words) {
        row[0] |= first;
        if (k1 > k0) row[1] |= second;
      }
      continue;
    }
    for (int k = k0; k <= k1; ++k) mask_[static_cast<size_t>(k)] = bits_between(r.x, r.x + r.width, 64 * k);
    for (int y = 0; y < r.height; ++y, row += words)
      for (int k = k0; k <= k1; ++k) row[k - k0] |= mask_[static_cast<size_t>(k)];
  }
  words_ = words;
  spans_from_bits(rows);
}

void CanvasSpans::grow_from(const CanvasSpans& inner, int width, int height) {
  const int words = (width + 63) / 64;
  const int inner_rows = inner.rows();
  CV_Assert(inner.words_ <= words && inner_rows <= height);
  words_ = words;
  bits_.assign(static_cast<size_t>(height) * words, 0);
  // Inner's rows widened to `words` words after an empty row (row -1), so the
  // loop reads a row's neighbours without bounds checks; rows outside inner
  // read the empty one.
  padded_.assign(static_cast<size_t>(inner_rows + 1) * words, 0);
  for (int y = 0; y < inner_rows; ++y)
    std::copy_n(inner.bits_.data() + static_cast<size_t>(y) * inner.words_, inner.words_,
                padded_.data() + static_cast<size_t>(y + 1) * words);
  auto inner_row = [&](int y) -> const uint64_t* {
    return padded_.data() + (y < 0 || y >= inner_rows ? 0 : static_cast<size_t>(y + 1) * words);
  };
  for (int y = 0; y < height; ++y) {
    uint64_t* row = bits_.data() + static_cast<size_t>(y) * words;
    const uint64_t *up = inner_row(y - 1), *here = inner_row(y), *down = inner_row(y + 1);
    for (int k = 0; k < words; ++k) {
      const uint64_t left = k > 0 ? here[k - 1] >> 63 : 0, right = k + 1 < words ? here[k + 1] << 63 : 0;
      row[k] = here[k] | (here[k] << 1) | left | (here[k] >> 1) | right | up[k] | down[k];
    }
    if (width % 64) row[words - 1] &= (uint64_t{1} << (width % 64)) - 1;
  }
  spans_from_bits(height);
}

void CanvasSpans::spans_from_bits(int rows) {
  first_.assign(static_cast<size_t>(rows) + 1, 0);
  spans_.clear();
  for (int y = 0; y < rows; ++y) {
    first_[static_cast<size_t>(y)] = static_cast<int>(spans_.size());
    append_runs(bits_.data() + static_cast<size_t>(y) * words_, words_);
  }
  first_[static_cast<size_t>(rows)] = static_cast<int>(spans_.size());
}

void CanvasSpans::cover(const cv::Rect& clip) {
  const int rows = clip.y + clip.height;
  words_ = (clip.x + clip.width + 63) / 64;
  bits_.assign(static_cast<size_t>(rows) * words_, 0);
  for (int y = clip.y; y < rows; ++y)
    for (int k = 0; k < words_; ++k)
      bits_[static_cast<size_t>(y) * words_ + k] = bits_between(clip.x, clip.x + clip.width, 64 * k);
  spans_from_bits(rows);
}

int CanvasSpans::pixels() const {
  int n = 0;
  for (const Span& s : spans_) n += s.end - s.begin;
  return n;
}

namespace {

// One canvas row's samples: the source point moves by (a, b) per canvas pixel
// from (sx0, sy0) at x = 0. Coordinates are clamped to the image (border
// replicated; a NaN becomes 0), then bilinear.
void warp_row_scalar(const cv::Mat& image, float sx0, float sy0, float a, float b, int begin, int end, float* out) {
  const float max_x = static_cast<float>(image.cols - 1), max_y = static_cast<float>(image.rows - 1);
  const size_t step = image.step[0];
  for (int x = begin; x < end; ++x) {
    float sx = a * static_cast<float>(x) + sx0, sy = b * static_cast<float>(x) + sy0;
    sx = sx > 0.0f ? sx : 0.0f;
    sy = sy > 0.0f ? sy : 0.0f;
    sx = std::min(sx, max_x);
    sy = std::min(sy, max_y);
    const int ix = std::min(static_cast<int>(sx), image.cols - 2), iy = std::min(static_cast<int>(sy), image.rows - 2);
    const float fx = sx - static_cast<float>(ix), fy = sy - static_cast<float>(iy);
    const uint8_t* p = image.ptr<uint8_t>(iy) + ix;
    const uint8_t* q = p + step;
    const float top = static_cast<float>(p[0]) + fx * (static_cast<float>(p[1]) - static_cast<float>(p[0]));
    const float bottom = static_cast<float>(q[0]) + fx * (static_cast<float>(q[1]) - static_cast<float>(q[0]));
    out[x] = top + fy * (bottom - top);
  }
}

#if FT_HAVE_AVX2_PATH
// The same, N pixels per step (8: AVX2, 16: AVX-512), written once with GCC's
// vector extensions; only the gather is an intrinsic per width. Each pixel's
// two horizontal neighbours come from one 32-bit gather per image row, of the
// 4 bytes ending one past the right neighbour (2 bytes before the pixel), or
// the image's first 4 for the first two pixels, shifted so the pixel lands in
// the low byte: no read leaves the image, wherever its memory ends. Requires an
// image of at least 2 rows and 4 columns; writes up to N - 1 floats past `end`.
template <int N>
struct WarpLanes {
  typedef float Floats __attribute__((vector_size(4 * N)));
  typedef int Ints __attribute__((vector_size(4 * N)));
  typedef unsigned Words __attribute__((vector_size(4 * N)));
};

// (Results by reference: a function returning a wide vector would have an
// ABI that differs between targets.)
FT_TARGET_AVX2 inline void gather_words(const uint8_t* base, const WarpLanes<8>::Ints& at, WarpLanes<8>::Words& out) {
  out = (WarpLanes<8>::Words)_mm256_i32gather_epi32(reinterpret_cast<const int*>(base), (__m256i)at, 1);
}

FT_AVX512_WARNINGS_OFF
FT_TARGET_AVX512 inline void gather_words(const uint8_t* base, const WarpLanes<16>::Ints& at,
                                          WarpLanes<16>::Words& out) {
  out = (WarpLanes<16>::Words)_mm512_i32gather_epi32((__m512i)at, base, 1);
}
FT_AVX512_WARNINGS_ON

template <int N>
FT_ALWAYS_INLINE void warp_row_lanes(const cv::Mat& image, float sx0, float sy0, float a, float b, int begin, int end,
                                     float* out) {
  using Floats = typename WarpLanes<N>::Floats;
  using Ints = typename WarpLanes<N>::Ints;
  using Words = typename WarpLanes<N>::Words;
  Floats lanes;
  for (int k = 0; k < N; ++k) lanes[k] = static_cast<float>(k);
  const float max_x = static_cast<float>(image.cols - 1), max_y = static_cast<float>(image.rows - 1);
  const int last_ix = image.cols - 2, last_iy = image.rows - 2, step = static_cast<int>(image.step[0]);
  const uint8_t* bottom_row = image.data + image.step[0];
  for (int x = begin; x < end; x += N) {
    const Floats xs = static_cast<float>(x) + lanes;
    Floats sx = a * xs + sx0, sy = b * xs + sy0;
    sx = sx > 0.0f ? sx : 0.0f;  // a NaN becomes 0
    sy = sy > 0.0f ? sy : 0.0f;
    sx = sx < max_x ? sx : max_x;
    sy = sy < max_y ? sy : max_y;
    Ints ix = __builtin_convertvector(sx, Ints), iy = __builtin_convertvector(sy, Ints);
    ix = ix < last_ix ? ix : last_ix;
    iy = iy < last_iy ? iy : last_iy;
    const Floats fx = sx - __builtin_convertvector(ix, Floats), fy = sy - __builtin_convertvector(iy, Floats);
    const Ints offset = iy * step + ix;
    Ints start = offset - 2;
    start = start > 0 ? start : 0;
    const Words shift = (Words)((offset - start) * 8);
    Words top, bottom;
    gather_words(image.data, start, top);
    gather_words(bottom_row, start, bottom);
    top >>= shift;
    bottom >>= shift;
    const Floats p00 = __builtin_convertvector((Ints)(top & 0xffu), Floats);
    const Floats p01 = __builtin_convertvector((Ints)((top >> 8) & 0xffu), Floats);
    const Floats p10 = __builtin_convertvector((Ints)(bottom & 0xffu), Floats);
    const Floats p11 = __builtin_convertvector((Ints)((bottom >> 8) & 0xffu), Floats);
    const Floats t = p00 + fx * (p01 - p00), u = p10 + fx * (p11 - p10);
    const Floats v = t + fy * (u - t);
    std::memcpy(out + x, &v, sizeof(v));
  }
}

// (flatten: the body and its gathers are inlined here, into a function of the
// gather's target; the generic body alone may not inline a target intrinsic.)
FT_TARGET_AVX2 __attribute__((flatten)) void warp_row_avx2(const cv::Mat& image, float sx0, float sy0, float a,
                                                           float b, int begin, int end, float* out) {
  warp_row_lanes<8>(image, sx0, sy0, a, b, begin, end, out);
}

FT_AVX512_WARNINGS_OFF
FT_TARGET_AVX512 __attribute__((flatten)) void warp_row_avx512(const cv::Mat& image, float sx0, float sy0, float a,
                                                               float b, int begin, int end, float* out) {
  warp_row_lanes<16>(image, sx0, sy0, a, b, begin, end, out);
}
FT_AVX512_WARNINGS_ON
#endif

}  // namespace

void warp_spans(const cv::Mat& image, const Similarity& canvas_to_image, const CanvasSpans& spans, float* canvas,
                size_t stride) {
  CV_Assert(image.type() == CV_8UC1 && image.cols >= 2 && image.rows >= 2);
  const float a = canvas_to_image.a, b = canvas_to_image.b;
#if FT_HAVE_AVX2_PATH
  const bool vector = cpu_has_avx2_fma() && image.cols >= 4 &&
                      image.step[0] * static_cast<size_t>(image.rows) < (size_t{1} << 30);
  const bool avx512 = cpu_has_avx512();
#endif
  for (int y = 0; y < spans.rows(); ++y) {
    const float fy = static_cast<float>(y);
    const float sx0 = canvas_to_image.tx - b * fy, sy0 = canvas_to_image.ty + a * fy;
    float* out = canvas + static_cast<size_t>(y) * stride;
    for (const Span* s = spans.begin(y); s != spans.end(y); ++s) {
#if FT_HAVE_AVX2_PATH
      if (vector) {
        if (avx512)
          warp_row_avx512(image, sx0, sy0, a, b, s->begin, s->end, out);
        else
          warp_row_avx2(image, sx0, sy0, a, b, s->begin, s->end, out);
        continue;
      }
#endif
      warp_row_scalar(image, sx0, sy0, a, b, s->begin, s->end, out);
    }
  }
}

}  // namespace ft
