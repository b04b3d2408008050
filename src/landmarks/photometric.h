// Photometric jitter for training starts: a webcam's look on a photo's face.
//
// Represents: one random draw of the ways a webcam frame differs from the
// 300-W photos the trainer learns from (optics and focus blur, exposure and
// contrast, the sensor's tone curve, sensor noise, MJPEG compression), and
// its application to a gray image. The trainer degrades the prepared face
// region of a share of its starts (TrainOptions::photometric_share), so the
// regressors see both kinds of image.
// Requires: a CV_8UC1 image of at least 2x2 pixels.
// Promises: deterministic for a given jitter (the noise has its own seed); the
// output has the input's size and type; an identity jitter returns a copy.
// Thread safety: the functions are reentrant (no shared state).
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include <opencv2/core.hpp>

namespace ft {

struct PhotometricJitter {
  float blur_sigma = 0.0f;     // Gaussian blur, image pixels (0 = none)
  float contrast = 1.0f;       // gain around the image's mean
  float brightness = 0.0f;     // gray levels added after the gain
  float gamma = 1.0f;          // tone curve out = 255 (in / 255)^gamma
  float noise_sigma = 0.0f;    // Gaussian noise, gray levels (0 = none)
  int jpeg_quality = 0;        // JPEG round trip at this quality (0 = none)
  uint64_t noise_seed = 0;
};

// Ranges, per draw: blur sigma 0-1.5 px, contrast 0.5-1, brightness -25..25,
// gamma 0.6-1.6 (log-uniform), noise 0-6 gray levels, JPEG quality 30-90 on
// half of the draws.
PhotometricJitter draw_photometric_jitter(std::mt19937& rng);

// Those ranges in words, for a model's metadata.
std::string photometric_ranges();

// out = the jittered in (out may not alias in).
void apply_photometric_jitter(const cv::Mat& in, const PhotometricJitter& jitter, cv::Mat& out);

}  // namespace ft
