// `facetrack fit`: runs the 3D kernel on landmarks from a CSV file (through the
// public C ABI, ft_push_landmarks) and writes one ft_state row per frame.
//   LM.csv: header, then frame,timestamp_us,x0,y0,...,x67,y67 (empty = missing);
//   LF or CRLF line endings (Python's csv module writes CRLF).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include <stdexcept>

#include "cli/command.h"
#include "cli/state_csv.h"
#include "cli/state_csv_reader.h"
#include "common/error.h"
#include "facetrack.h"

namespace {

// One line without its line ending (LF or CRLF); false at the end of the file.
bool read_line(std::istream& in, std::string& line) {
  if (!std::getline(in, line)) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

std::string column_name(const std::vector<std::string>& header, size_t column) {
  return column < header.size() && !header[column].empty() ? header[column] : ft::format("%zu", column + 1);
}

float parse_coordinate(const std::string& cell, size_t line_no, const std::string& column) {
  if (cell.empty()) return NAN;
  char* end = nullptr;
  float v = std::strtof(cell.c_str(), &end);
  if (end == cell.c_str() || *end != '\0')
    throw ft::cli::UsageError(ft::format("line %zu, column %s: '%s' is not a number", line_no, column.c_str(), cell.c_str()));
  return v;
}

int64_t parse_timestamp(const std::string& cell, size_t line_no, const std::string& column) {
  char* end = nullptr;
  const long long v = std::strtoll(cell.c_str(), &end, 10);
  if (cell.empty() || *end != '\0')
    throw ft::cli::UsageError(ft::format("line %zu, column %s: '%s' is not a whole number of microseconds", line_no,
                                         column.c_str(), cell.c_str()));
  return v;
}

int run_fit(int argc, char** argv) {
  ft::cli::Args args(argc, argv, {"--in", "--out", "--width", "--height", "--focal", "--motion", "--ipd", "--jaw-convention",
                                   "--registration-frames"},
                     {"--robust"});
  if (args.has("--help") || !args.has("--in") || !args.has("--out") || !args.has("--width") || !args.has("--height")) {
    std::printf("usage: facetrack fit --in LM.csv --out STATES.csv --width W --height H [--focal F]\n"
                "                     [--motion zero|cv] [--robust] [--ipd MM] [--jaw-convention outline|surface]\n"
                "                     [--registration-frames N]\n"
                "  --jaw-convention: where the points put the jaw (facetrack.h's ft_jaw_convention): outline\n"
                "  (default; 300-W, dlib) or surface (a fitted 3D face's, as AFLW2000-3D).\n"
                "  --registration-frames: ft_config.registration_frames (the shape is frozen after at most N\n"
                "  tracked frames; default 60).\n");
    return args.has("--help") ? 0 : 2;
  }
  ft_config config;
  ft_config_init(&config);
  config.focal_length_px = static_cast<float>(args.get_double("--focal", 0));
  config.interpupillary_mm = static_cast<float>(args.get_double("--ipd", 63));
  config.motion_model = args.get("--motion", "zero") == "cv" ? FT_MOTION_CONSTANT_VELOCITY : FT_MOTION_ZERO_ORDER;
  config.robust_landmarks = args.has("--robust") ? 1 : 0;
  config.registration_frames = static_cast<int32_t>(args.get_int("--registration-frames", config.registration_frames));
  const std::string jaw = args.get("--jaw-convention", "outline");
  if (jaw != "outline" && jaw != "surface") throw ft::cli::UsageError("--jaw-convention takes outline or surface");
  ft_tracker* tracker = nullptr;
  if (ft_create(&config, &tracker) != FT_OK) throw ft::Error(ft::Status::kInvalidArgument, ft_last_error());
  std::unique_ptr<ft_tracker, void (*)(ft_tracker*)> guard(tracker, ft_destroy);

  std::ifstream in(args.get("--in"));
  if (!in) throw ft::Error(ft::Status::kIo, "cannot read " + args.get("--in"));
  ft::cli::StateCsvWriter out(args.get("--out"));
  std::string line;
  read_line(in, line);
  const std::vector<std::string> header = ft::cli::split_cells(line);
  size_t line_no = 1, frames = 0, tracked = 0;
  while (read_line(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string> cells = ft::cli::split_cells(line);
    if (cells.size() != 2 + 2 * FT_LANDMARK_COUNT)
      throw ft::cli::UsageError(ft::format("line %zu: %zu columns, expected %d", line_no, cells.size(),
                                           2 + 2 * FT_LANDMARK_COUNT));
    ft_landmarks lm;
    ft_landmarks_init(&lm);
    lm.image_width = static_cast<int32_t>(args.get_int("--width", 0));
    lm.image_height = static_cast<int32_t>(args.get_int("--height", 0));
    lm.timestamp_us = parse_timestamp(cells[1], line_no, column_name(header, 1));
    lm.jaw_convention = jaw == "surface" ? FT_JAW_SURFACE : FT_JAW_OUTLINE;
    for (int i = 0; i < FT_LANDMARK_COUNT; ++i)
      for (int axis = 0; axis < 2; ++axis) {
        const size_t column = static_cast<size_t>(2 + 2 * i + axis);
        lm.points[i][axis] = parse_coordinate(cells[column], line_no, column_name(header, column));
      }
    if (ft_push_landmarks(tracker, &lm) != FT_OK)
      throw ft::Error(ft::Status::kInvalidArgument, ft::format("line %zu: %s", line_no, ft_tracker_error(tracker)));
    ft_state state;
    state.struct_size = sizeof(state);
    ft_get_state(tracker, &state);
    out.write(state);
    ++frames;
    tracked += state.tracking == FT_TRACKING_TRACKING ? 1 : 0;
  }
  out.flush();
  std::fprintf(stderr, "fit: %zu frames, %zu tracked\n", frames, tracked);
  return 0;
}

}  // namespace

FT_REGISTER_COMMAND("fit", "fit the 3D face model to landmarks from a CSV file (LM.csv -> STATES.csv)", run_fit);
