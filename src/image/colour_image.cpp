#include "image/colour_image.h"

#include <cstring>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace ft {

namespace {

// I420 with the chroma rows at stride/2, copied to OpenCV's packed layout (rows
// of `width` bytes: Y, then U and V as quarter-size planes) and converted.
cv::Mat i420_to_bgr(const Frame& frame, cv::Mat& scratch) {
  const int w = frame.width, h = frame.height;
  const size_t stride = static_cast<size_t>(frame.stride);
  const auto* src = static_cast<const unsigned char*>(frame.data);
  cv::Mat packed(h * 3 / 2, w, CV_8UC1);
  unsigned char* dst = packed.data;
  for (int y = 0; y < h; ++y, dst += w) std::memcpy(dst, src + y * stride, static_cast<size_t>(w));
  const unsigned char* chroma = src + stride * static_cast<size_t>(h);
  for (int plane = 0; plane < 2; ++plane) {
    const unsigned char* rows = chroma + plane * (stride / 2) * static_cast<size_t>(h / 2);
    for (int y = 0; y < h / 2; ++y, dst += w / 2) std::memcpy(dst, rows + y * (stride / 2), static_cast<size_t>(w / 2));
  }
  cv::cvtColor(packed, scratch, cv::COLOR_YUV2BGR_I420);
  return scratch;
}

// A packed frame of `type` pixels converted by OpenCV's `code` into scratch.
cv::Mat converted(const Frame& frame, int type, int code, cv::Mat& scratch) {
  void* data = const_cast<void*>(frame.data);  // cv::Mat wants non-const; we never write through it
  cv::cvtColor(cv::Mat(frame.height, frame.width, type, data, static_cast<size_t>(frame.stride)), scratch, code);
  return scratch;
}

}  // namespace

cv::Mat to_bgr(const Frame& frame, cv::Mat& scratch) {
  void* data = const_cast<void*>(frame.data);  // cv::Mat wants non-const; we never write through it
  const size_t step = static_cast<size_t>(frame.stride);
  const int w = frame.width, h = frame.height;
  switch (frame.format) {
    case PixelFormat::kGray8:
      return cv::Mat();
    case PixelFormat::kBgr24:
      return cv::Mat(h, w, CV_8UC3, data, step);
    case PixelFormat::kRgb24:
      return converted(frame, CV_8UC3, cv::COLOR_RGB2BGR, scratch);
    case PixelFormat::kRgba32:
      return converted(frame, CV_8UC4, cv::COLOR_RGBA2BGR, scratch);
    case PixelFormat::kBgra32:
      return converted(frame, CV_8UC4, cv::COLOR_BGRA2BGR, scratch);
    case PixelFormat::kYuyv:
      return converted(frame, CV_8UC2, cv::COLOR_YUV2BGR_YUYV, scratch);
    case PixelFormat::kNv12: {
      const cv::Mat y(h, w, CV_8UC1, data, step);
      const cv::Mat uv(h / 2, w / 2, CV_8UC2, static_cast<unsigned char*>(data) + step * static_cast<size_t>(h), step);
      cv::cvtColorTwoPlane(y, uv, scratch, cv::COLOR_YUV2BGR_NV12);
      return scratch;
    }
    case PixelFormat::kI420:
      return i420_to_bgr(frame, scratch);
    default:
      throw Error(Status::kUnsupportedFormat, format("frame.format %d is not supported", static_cast<int>(frame.format)));
  }
}

}  // namespace ft
