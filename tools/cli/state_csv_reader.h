// ft::cli::StateCsvReader - reads back the STATES.csv that StateCsvWriter writes
// (`facetrack fit --out`, `facetrack track --csv`, `facetrack mouse --csv`).
//
// Represents: an open CSV file of ft_state rows. Columns are found by their
// header names, so files with more or fewer appended columns read the same;
// frame, yaw, pitch and roll are required; every other field read here
// (tracking, timestamp_us, confidence, translation, quaternion, the AUs by ft_au_name) is
// optional: without a tracking column every row counts as tracked (e.g. the
// TRUTH.csv of `facetrack synth`), without confidence a tracked row counts as
// confident, without qw..qz a tracked row counts as having a pose (qw = 1: its
// yaw/pitch/roll are given), and the rest stays zero.
// Requires: a readable path. Promises: throws ft::Error(ft::Status::kIo) naming the
// path when it cannot open it, and Status::kInvalidArgument naming the line and
// column for a malformed cell. Thread safety: one thread per reader.
#pragma once

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "facetrack.h"

namespace ft::cli {

class StateCsvReader {
 public:
  explicit StateCsvReader(const std::string& path);
  bool next(ft_state& out);  // false at the end of the file

 private:
  float number(const std::vector<std::string>& cells, const std::string& column, float fallback) const;

  std::string path_;
  std::ifstream in_;
  std::map<std::string, size_t> columns_;
  size_t line_no_ = 1;
};

// The comma-separated cells of one CSV line (no quoting; a trailing comma is an empty last cell).
std::vector<std::string> split_cells(const std::string& line);

}  // namespace ft::cli
