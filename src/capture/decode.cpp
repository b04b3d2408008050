#include "capture/decode.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace ft {

Frame frame_view(const cv::Mat& image, PixelFormat pixel_format, int64_t timestamp_us) {
  Frame f;
  f.data = image.data;
  f.width = image.cols;
  f.height = image.rows;
  f.stride = static_cast<int32_t>(image.step[0]);
  f.format = pixel_format;
  f.timestamp_us = timestamp_us;
  return f;
}

void CapturedFrame::set_view(PixelFormat pixel_format, int64_t timestamp_us) {
  frame = frame_view(storage, pixel_format, timestamp_us);
}

bool decode_yuyv(const uint8_t* data, size_t bytes, int width, int height, int bytes_per_line,
                 DecodeTarget target, int64_t timestamp_us, CapturedFrame& out) {
  if (data == nullptr || width <= 0 || height <= 0 || width % 2 != 0 || bytes_per_line < 2 * width)
    return false;
  if (bytes < static_cast<size_t>(bytes_per_line) * static_cast<size_t>(height)) return false;
  // A view of the driver buffer; copied (or converted) before the buffer is re-queued.
  cv::Mat packed(height, width, CV_8UC2, const_cast<uint8_t*>(data), static_cast<size_t>(bytes_per_line));
  if (target == DecodeTarget::kColor) {
    cv::cvtColor(packed, out.storage, cv::COLOR_YUV2BGR_YUYV);
    out.set_view(PixelFormat::kBgr24, timestamp_us);
  } else {
    packed.copyTo(out.storage);
    out.set_view(PixelFormat::kYuyv, timestamp_us);
  }
  return true;
}

bool decode_mjpeg(const uint8_t* data, size_t bytes, int width, int height, DecodeTarget target,
                  int64_t timestamp_us, CapturedFrame& out) {
  if (data == nullptr || bytes < 4) return false;
  // Every JPEG starts with SOI (FF D8); a buffer without it is a partial frame.
  if (data[0] != 0xFF || data[1] != 0xD8) return false;
  cv::Mat encoded(1, static_cast<int>(bytes), CV_8UC1, const_cast<uint8_t*>(data));
  bool color = target == DecodeTarget::kColor;
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(encoded, color ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
    return false;  // corrupt stream: the caller skips the frame
  }
  if (decoded.empty() || decoded.cols != width || decoded.rows != height) return false;
  out.storage = decoded;
  out.set_view(color ? PixelFormat::kBgr24 : PixelFormat::kGray8, timestamp_us);
  return true;
}

std::string fourcc_name(uint32_t fourcc) {
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i) {
    char c = static_cast<char>((fourcc >> (8 * i)) & 0xFF);
    s[static_cast<size_t>(i)] = (c >= 32 && c < 127) ? c : '?';
  }
  return s;
}

}  // namespace ft
