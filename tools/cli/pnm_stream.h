// A stream of binary PNM images (P6 = BGR-as-RGB colour, P5 = gray) on a FILE*.
//
// Represents: the pipe format between `facetrack decode`, `facetrack encode` and
// the examples (C, Python, C#), chosen because any language reads it in a few
// lines and ffmpeg speaks it too (-f image2pipe -c:v ppm). Frames are simply
// concatenated, each with its own "P6\n<w> <h>\n255\n" header.
// Promises: read_pnm returns false at a clean end of stream and throws ft::Error
// (Status::kIo) on a truncated or malformed frame. Pixels are converted between
// PNM's RGB order and OpenCV's BGR.
// Thread safety: one thread per stream.
#pragma once

#include <cstdio>

#include <opencv2/core.hpp>

namespace ft::cli {

void write_pnm(std::FILE* out, const cv::Mat& bgr_or_gray);
bool read_pnm(std::FILE* in, cv::Mat& bgr_or_gray);

}  // namespace ft::cli
