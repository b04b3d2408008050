// STATES.csv writer shared by `facetrack fit`, `facetrack track` and `facetrack mouse`.
//
// Represents: an open CSV file with one header line and one row per ft_state.
// Columns, in this order (the fixed part is the contract of issue 4):
//   frame,tracking,yaw,pitch,roll,tx_mm,ty_mm,tz_mm,yaw_std,pitch_std,roll_std,
//   <one column per AU, named by ft_au_name()>,
//   eyelid_left_mm,eyelid_right_mm,mouth_width_mm,mouth_height_mm,
//   then appended: timestamp_us,confidence,shape_registered,tx_std_mm,ty_std_mm,
//   tz_std_mm,qw,qx,qy,qz,<one <au>_std column per AU>,detected,latency_us
// Angles in degrees, lengths in mm, as in ft_state. `tracking` is the ft_tracking value.
// Requires: a writable path. Promises: throws ft::Error(ft::Status::kIo) naming the path
// when it cannot open or write; every row is complete when write() returns.
// Thread safety: one thread per writer.
#pragma once

#include <cstdio>
#include <string>

#include "facetrack.h"

namespace ft::cli {

class StateCsvWriter {
 public:
  explicit StateCsvWriter(const std::string& path);  // "-" writes to stdout
  ~StateCsvWriter();
  StateCsvWriter(const StateCsvWriter&) = delete;
  StateCsvWriter& operator=(const StateCsvWriter&) = delete;

  void write(const ft_state& state);
  void flush();

  // The header line without the trailing newline (for tests and readers).
  static std::string header();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  bool owns_file_ = false;
};

}  // namespace ft::cli
