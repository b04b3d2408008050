#include "image/gray_image.h"

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace ft {

namespace {

bool is_planar_yuv(PixelFormat format) { return format == PixelFormat::kNv12 || format == PixelFormat::kI420; }

const char* format_name(PixelFormat format) {
  switch (format) {
    case PixelFormat::kGray8: return "GRAY8";
    case PixelFormat::kRgb24: return "RGB24";
    case PixelFormat::kBgr24: return "BGR24";
    case PixelFormat::kRgba32: return "RGBA32";
    case PixelFormat::kBgra32: return "BGRA32";
    case PixelFormat::kYuyv: return "YUYV";
    case PixelFormat::kNv12: return "NV12";
    case PixelFormat::kI420: return "I420";
    default: return "unknown";
  }
}

// The caller's raw value, for messages about a format that may be none of ours.
int format_value(PixelFormat format) { return static_cast<int>(format); }

}  // namespace

int bytes_per_pixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::kGray8: return 1;
    case PixelFormat::kRgb24:
    case PixelFormat::kBgr24: return 3;
    case PixelFormat::kRgba32:
    case PixelFormat::kBgra32: return 4;
    case PixelFormat::kYuyv: return 2;
    case PixelFormat::kNv12:
    case PixelFormat::kI420: return 1;
    default: return 0;
  }
}

size_t frame_byte_size(const Frame& frame) {
  size_t first_plane = static_cast<size_t>(frame.stride) * static_cast<size_t>(frame.height);
  if (frame.format == PixelFormat::kNv12) return first_plane + first_plane / 2;  // UV: h/2 rows of stride
  if (frame.format == PixelFormat::kI420) return first_plane + 2 * (first_plane / 4);  // U, V: h/2 rows of stride/2
  return first_plane;
}

void validate_frame(const Frame& frame) {
  if (frame.data == nullptr) throw Error(Status::kNullPointer, "frame.data is NULL");
  int bpp = bytes_per_pixel(frame.format);
  if (bpp == 0)
    throw Error(Status::kUnsupportedFormat,
                format("frame.format %d is not an ft_pixel_format (0..7)", format_value(frame.format)));
  if (frame.width <= 0 || frame.height <= 0)
    throw Error(Status::kBadDimensions,
                format("frame size %dx%d: width and height must be positive", frame.width, frame.height));
  if (frame.width > kMaxDimension || frame.height > kMaxDimension)
    throw Error(Status::kBadDimensions, format("frame size %dx%d exceeds the limit of %d pixels per side",
                                              frame.width, frame.height, kMaxDimension));
  bool needs_even_width = frame.format == PixelFormat::kYuyv || is_planar_yuv(frame.format);
  if (needs_even_width && frame.width % 2 != 0)
    throw Error(Status::kBadDimensions,
                format("%s needs an even width, got %d", format_name(frame.format), frame.width));
  if (is_planar_yuv(frame.format) && frame.height % 2 != 0)
    throw Error(Status::kBadDimensions,
                format("%s needs an even height, got %d", format_name(frame.format), frame.height));
  int64_t row_bytes = static_cast<int64_t>(frame.width) * bpp;
  if (frame.stride < row_bytes)
    throw Error(Status::kBadStride, format("frame.stride %d is smaller than one %s row of %lld bytes",
                                          frame.stride, format_name(frame.format),
                                          static_cast<long long>(row_bytes)));
  // A stride far beyond a row is almost always a caller bug (e.g. bytes of the
  // whole image passed as stride); refuse it rather than read far out of bounds.
  if (frame.stride > 4 * kMaxDimension * 4)
    throw Error(Status::kBadStride, format("frame.stride %d is absurdly large", frame.stride));
  if (frame.format == PixelFormat::kI420 && frame.stride % 2 != 0)
    throw Error(Status::kBadStride, format("I420 needs an even stride (chroma rows are stride/2), got %d",
                                          frame.stride));
}

cv::Mat to_gray(const Frame& frame, cv::Mat& scratch) {
  void* data = const_cast<void*>(frame.data);  // cv::Mat wants non-const; we never write through it
  size_t step = static_cast<size_t>(frame.stride);
  switch (frame.format) {
    case PixelFormat::kGray8:
    case PixelFormat::kNv12:
    case PixelFormat::kI420:  // the Y plane of planar YUV is the gray image
      return cv::Mat(frame.height, frame.width, CV_8UC1, data, step);
    case PixelFormat::kRgb24:
      cv::cvtColor(cv::Mat(frame.height, frame.width, CV_8UC3, data, step), scratch, cv::COLOR_RGB2GRAY);
      return scratch;
    case PixelFormat::kBgr24:
      cv::cvtColor(cv::Mat(frame.height, frame.width, CV_8UC3, data, step), scratch, cv::COLOR_BGR2GRAY);
      return scratch;
    case PixelFormat::kRgba32:
      cv::cvtColor(cv::Mat(frame.height, frame.width, CV_8UC4, data, step), scratch, cv::COLOR_RGBA2GRAY);
      return scratch;
    case PixelFormat::kBgra32:
      cv::cvtColor(cv::Mat(frame.height, frame.width, CV_8UC4, data, step), scratch, cv::COLOR_BGRA2GRAY);
      return scratch;
    case PixelFormat::kYuyv:
      cv::cvtColor(cv::Mat(frame.height, frame.width, CV_8UC2, data, step), scratch, cv::COLOR_YUV2GRAY_YUYV);
      return scratch;
    default:
      throw Error(Status::kUnsupportedFormat, format("frame.format %d is not supported", format_value(frame.format)));
  }
}

}  // namespace ft
