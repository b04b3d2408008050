#include "cli/pnm_stream.h"

#include <cctype>
#include <string>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "facetrack.h"

namespace ft::cli {

void write_pnm(std::FILE* out, const cv::Mat& image) {
  cv::Mat pixels;
  if (image.channels() == 3)
    cv::cvtColor(image, pixels, cv::COLOR_BGR2RGB);
  else
    pixels = image.isContinuous() ? image : image.clone();
  std::fprintf(out, "P%c\n%d %d\n255\n", image.channels() == 3 ? '6' : '5', image.cols, image.rows);
  size_t bytes = pixels.total() * pixels.elemSize();
  if (std::fwrite(pixels.data, 1, bytes, out) != bytes) throw Error(ft::Status::kIo, "write to the output stream failed");
}

namespace {

// Next header integer, skipping whitespace and # comments; -1 at EOF or garbage.
int read_header_int(std::FILE* in) {
  int c = std::fgetc(in);
  while (c != EOF && (std::isspace(c) || c == '#')) {
    if (c == '#')
      while (c != EOF && c != '\n') c = std::fgetc(in);
    c = std::fgetc(in);
  }
  if (c == EOF || !std::isdigit(c)) return -1;
  long v = 0;
  while (c != EOF && std::isdigit(c) && v < 1000000) {
    v = v * 10 + (c - '0');
    c = std::fgetc(in);
  }
  return static_cast<int>(v);  // the single whitespace after the number is consumed
}

}  // namespace

bool read_pnm(std::FILE* in, cv::Mat& image) {
  int p = std::fgetc(in);
  if (p == EOF) return false;
  int kind = std::fgetc(in);
  if (p != 'P' || (kind != '5' && kind != '6'))
    throw Error(ft::Status::kIo, "input is not a binary PPM/PGM stream (expected P6 or P5)");
  int width = read_header_int(in), height = read_header_int(in), maxval = read_header_int(in);
  if (width <= 0 || height <= 0 || width > FT_MAX_DIMENSION || height > FT_MAX_DIMENSION || maxval != 255)
    throw Error(ft::Status::kIo, format("bad PNM header (%d x %d, maxval %d): need 8-bit images up to %d pixels",
                                  width, height, maxval, FT_MAX_DIMENSION));
  cv::Mat pixels(height, width, kind == '6' ? CV_8UC3 : CV_8UC1);
  size_t bytes = pixels.total() * pixels.elemSize();
  if (std::fread(pixels.data, 1, bytes, in) != bytes) throw Error(ft::Status::kIo, "truncated frame in the PNM stream");
  if (kind == '6')
    cv::cvtColor(pixels, image, cv::COLOR_RGB2BGR);
  else
    image = pixels;
  return true;
}

}  // namespace ft::cli
