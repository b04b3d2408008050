#include "landmarks/photometric.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace ft {

namespace {

// The ranges of a draw (see the header); photometric_ranges() words them.
constexpr float kMaxBlurSigma = 1.5f;
constexpr float kMinContrast = 0.5f;
constexpr float kMaxBrightness = 25.0f;
constexpr float kMinGamma = 0.6f, kMaxGamma = 1.6f;
constexpr float kMaxNoiseSigma = 6.0f;
constexpr float kJpegShare = 0.5f;
constexpr int kMinJpegQuality = 30, kMaxJpegQuality = 90;

}  // namespace

PhotometricJitter draw_photometric_jitter(std::mt19937& rng) {
  auto uniform = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); };
  PhotometricJitter j;
  j.blur_sigma = uniform(0.0f, kMaxBlurSigma);
  j.contrast = uniform(kMinContrast, 1.0f);
  j.brightness = uniform(-kMaxBrightness, kMaxBrightness);
  j.gamma = std::exp(uniform(std::log(kMinGamma), std::log(kMaxGamma)));
  j.noise_sigma = uniform(0.0f, kMaxNoiseSigma);
  j.jpeg_quality = uniform(0.0f, 1.0f) < kJpegShare
                       ? static_cast<int>(std::lround(uniform(static_cast<float>(kMinJpegQuality),
                                                              static_cast<float>(kMaxJpegQuality))))
                       : 0;
  // Two draws in a fixed order (within one expression the order would be the
  // compiler's choice, and so would the model).
  const uint64_t high = rng();
  const uint64_t low = rng();
  j.noise_seed = (high << 32) | low;
  return j;
}

std::string photometric_ranges() {
  char text[200];
  std::snprintf(text, sizeof(text),
                "blur 0-%g px, contrast %g-1, brightness +-%g, gamma %g-%g, noise 0-%g levels, JPEG %d-%d on %g of them",
                kMaxBlurSigma, kMinContrast, kMaxBrightness, kMinGamma, kMaxGamma, kMaxNoiseSigma, kMinJpegQuality,
                kMaxJpegQuality, kJpegShare);
  return text;
}

namespace {

// Contrast, brightness and the tone curve in one table: each depends on the
// gray level alone.
cv::Mat tone_table(const PhotometricJitter& j, double mean) {
  cv::Mat lut(1, 256, CV_8UC1);
  for (int v = 0; v < 256; ++v) {
    double x = mean + j.contrast * (v - mean) + j.brightness;
    x = std::clamp(x, 0.0, 255.0);
    lut.at<uint8_t>(0, v) = cv::saturate_cast<uint8_t>(255.0 * std::pow(x / 255.0, static_cast<double>(j.gamma)));
  }
  return lut;
}

}  // namespace

void apply_photometric_jitter(const cv::Mat& in, const PhotometricJitter& j, cv::Mat& out) {
  CV_Assert(in.type() == CV_8UC1 && in.cols >= 2 && in.rows >= 2 && in.data != out.data);
  cv::Mat work;
  // The order of a camera: optics, exposure and tone curve, sensor noise, compression.
  if (j.blur_sigma > 0.05f) {
    // Isolated: `in` may be a view whose parent has unset memory past it (a
    // buffer with a margin row), which a filter would otherwise read as border.
    cv::GaussianBlur(in, work, cv::Size(), j.blur_sigma, j.blur_sigma, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  } else {
    work = in.clone();
  }
  cv::LUT(work, tone_table(j, cv::mean(work)[0]), work);
  if (j.noise_sigma > 0.0f) {
    // The standard library's generator, not cv::RNG: OpenCV fills its normal
    // tables on first use without a lock, and the trainer jitters on several
    // threads at once (two threads then gave two different models).
    std::mt19937_64 rng(j.noise_seed);
    std::normal_distribution<float> noise(0.0f, j.noise_sigma);
    for (int y = 0; y < work.rows; ++y) {
      uint8_t* row = work.ptr<uint8_t>(y);
      for (int x = 0; x < work.cols; ++x)
        row[x] = cv::saturate_cast<uint8_t>(static_cast<float>(row[x]) + noise(rng));
    }
  }
  if (j.jpeg_quality > 0) {
    std::vector<uint8_t> bytes;
    cv::imencode(".jpg", work, bytes, {cv::IMWRITE_JPEG_QUALITY, j.jpeg_quality});
    work = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  }
  if (out.size() == work.size() && out.type() == work.type()) {
    work.copyTo(out);  // keeps out's allocation
  } else {
    out = work;
  }
}

}  // namespace ft
