#include "landmarks/canvas_warp.h"

#include <algorithm>
#include <cstdint>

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
void CanvasSpans::append_runs(const uint64_t* row, int words) {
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
    // Only the words the square touches (one or two for the shipped cells).
    const int k0 = r.x / 64, k1 = (r.x + r.width - 1) / 64;
    for (int k = k0; k <= k1; ++k) mask_[static_cast<size_t>(k)] = bits_between(r.x, r.x + r.width, 64 * k);
    for (int y = r.y; y < r.y + r.height; ++y) {
      uint64_t* row = bits_.data() + static_cast<size_t>(y) * words;
      for (int k = k0; k <= k1; ++k) row[k] |= mask_[static_cast<size_t>(k)];
    }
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
// The same, eight pixels per step: each pixel's two horizontal neighbours come
// from one 32-bit gather per image row. Requires an image of at least 2 rows and
// 4 columns; writes up to 7 floats past `end`.
FT_TARGET_AVX2 void warp_row_avx2(const cv::Mat& image, float sx0, float sy0, float a, float b, int begin, int end,
                                  float* out) {
  const __m256 lanes = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 zero = _mm256_setzero_ps();
  const __m256 max_x = _mm256_set1_ps(static_cast<float>(image.cols - 1));
  const __m256 max_y = _mm256_set1_ps(static_cast<float>(image.rows - 1));
  const __m256i last_ix = _mm256_set1_epi32(image.cols - 2), last_iy = _mm256_set1_epi32(image.rows - 2);
  const __m256i step = _mm256_set1_epi32(static_cast<int>(image.step[0]));
  const __m256i low_byte = _mm256_set1_epi32(0xff), two = _mm256_set1_epi32(2), zero_i = _mm256_setzero_si256();
  const __m256 va = _mm256_set1_ps(a), vb = _mm256_set1_ps(b);
  const __m256 vsx0 = _mm256_set1_ps(sx0), vsy0 = _mm256_set1_ps(sy0);
  const int* top_row = reinterpret_cast<const int*>(image.data);
  const int* bottom_row = reinterpret_cast<const int*>(image.data + image.step[0]);
  for (int x = begin; x < end; x += 8) {
    const __m256 xs = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(x)), lanes);
    // max_ps(v, 0) returns 0 for a NaN v (its second operand).
    __m256 sx = _mm256_min_ps(_mm256_max_ps(_mm256_fmadd_ps(va, xs, vsx0), zero), max_x);
    __m256 sy = _mm256_min_ps(_mm256_max_ps(_mm256_fmadd_ps(vb, xs, vsy0), zero), max_y);
    const __m256i ix = _mm256_min_epi32(_mm256_cvttps_epi32(sx), last_ix);
    const __m256i iy = _mm256_min_epi32(_mm256_cvttps_epi32(sy), last_iy);
    const __m256 fx = _mm256_sub_ps(sx, _mm256_cvtepi32_ps(ix));
    const __m256 fy = _mm256_sub_ps(sy, _mm256_cvtepi32_ps(iy));
    const __m256i offset = _mm256_add_epi32(_mm256_mullo_epi32(iy, step), ix);
    // Each gather reads the 4 bytes ending one past the pixel's right
    // neighbour (2 bytes before the pixel), or the image's first 4 for the
    // first two pixels, and shifts the pixel into the low byte: no read leaves
    // the image, wherever its memory ends.
    const __m256i start = _mm256_max_epi32(_mm256_sub_epi32(offset, two), zero_i);
    const __m256i shift = _mm256_slli_epi32(_mm256_sub_epi32(offset, start), 3);
    const __m256i top = _mm256_srlv_epi32(_mm256_i32gather_epi32(top_row, start, 1), shift);
    const __m256i bottom = _mm256_srlv_epi32(_mm256_i32gather_epi32(bottom_row, start, 1), shift);
    const __m256 p00 = _mm256_cvtepi32_ps(_mm256_and_si256(top, low_byte));
    const __m256 p01 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(top, 8), low_byte));
    const __m256 p10 = _mm256_cvtepi32_ps(_mm256_and_si256(bottom, low_byte));
    const __m256 p11 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(bottom, 8), low_byte));
    const __m256 t = _mm256_fmadd_ps(fx, _mm256_sub_ps(p01, p00), p00);
    const __m256 u = _mm256_fmadd_ps(fx, _mm256_sub_ps(p11, p10), p10);
    _mm256_storeu_ps(out + x, _mm256_fmadd_ps(fy, _mm256_sub_ps(u, t), t));
  }
}

FT_AVX512_WARNINGS_OFF
// warp_row_avx2 with 16 pixels per step; the same reads, the same arithmetic
// per pixel (so the same samples), writes up to 15 floats past `end`.
FT_TARGET_AVX512 void warp_row_avx512(const cv::Mat& image, float sx0, float sy0, float a, float b, int begin,
                                      int end, float* out) {
  const __m512 lanes = _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512 zero = _mm512_setzero_ps();
  const __m512 max_x = _mm512_set1_ps(static_cast<float>(image.cols - 1));
  const __m512 max_y = _mm512_set1_ps(static_cast<float>(image.rows - 1));
  const __m512i last_ix = _mm512_set1_epi32(image.cols - 2), last_iy = _mm512_set1_epi32(image.rows - 2);
  const __m512i step = _mm512_set1_epi32(static_cast<int>(image.step[0]));
  const __m512i low_byte = _mm512_set1_epi32(0xff), two = _mm512_set1_epi32(2), zero_i = _mm512_setzero_si512();
  const __m512 va = _mm512_set1_ps(a), vb = _mm512_set1_ps(b);
  const __m512 vsx0 = _mm512_set1_ps(sx0), vsy0 = _mm512_set1_ps(sy0);
  const uint8_t* top_row = image.data;
  const uint8_t* bottom_row = image.data + image.step[0];
  for (int x = begin; x < end; x += 16) {
    const __m512 xs = _mm512_add_ps(_mm512_set1_ps(static_cast<float>(x)), lanes);
    __m512 sx = _mm512_min_ps(_mm512_max_ps(_mm512_fmadd_ps(va, xs, vsx0), zero), max_x);
    __m512 sy = _mm512_min_ps(_mm512_max_ps(_mm512_fmadd_ps(vb, xs, vsy0), zero), max_y);
    const __m512i ix = _mm512_min_epi32(_mm512_cvttps_epi32(sx), last_ix);
    const __m512i iy = _mm512_min_epi32(_mm512_cvttps_epi32(sy), last_iy);
    const __m512 fx = _mm512_sub_ps(sx, _mm512_cvtepi32_ps(ix));
    const __m512 fy = _mm512_sub_ps(sy, _mm512_cvtepi32_ps(iy));
    const __m512i offset = _mm512_add_epi32(_mm512_mullo_epi32(iy, step), ix);
    const __m512i start = _mm512_max_epi32(_mm512_sub_epi32(offset, two), zero_i);
    const __m512i shift = _mm512_slli_epi32(_mm512_sub_epi32(offset, start), 3);
    const __m512i top = _mm512_srlv_epi32(_mm512_i32gather_epi32(start, top_row, 1), shift);
    const __m512i bottom = _mm512_srlv_epi32(_mm512_i32gather_epi32(start, bottom_row, 1), shift);
    const __m512 p00 = _mm512_cvtepi32_ps(_mm512_and_si512(top, low_byte));
    const __m512 p01 = _mm512_cvtepi32_ps(_mm512_and_si512(_mm512_srli_epi32(top, 8), low_byte));
    const __m512 p10 = _mm512_cvtepi32_ps(_mm512_and_si512(bottom, low_byte));
    const __m512 p11 = _mm512_cvtepi32_ps(_mm512_and_si512(_mm512_srli_epi32(bottom, 8), low_byte));
    const __m512 t = _mm512_fmadd_ps(fx, _mm512_sub_ps(p01, p00), p00);
    const __m512 u = _mm512_fmadd_ps(fx, _mm512_sub_ps(p11, p10), p10);
    _mm512_storeu_ps(out + x, _mm512_fmadd_ps(fy, _mm512_sub_ps(u, t), t));
  }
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
