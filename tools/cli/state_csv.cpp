#include "cli/state_csv.h"

#include <cerrno>
#include <cstring>

#include "common/error.h"

namespace ft::cli {

std::string StateCsvWriter::header() {
  std::string h = "frame,tracking,yaw,pitch,roll,tx_mm,ty_mm,tz_mm,yaw_std,pitch_std,roll_std";
  for (int i = 0; i < FT_AU_COUNT; ++i) h += std::string(",") + ft_au_name(i);
  h += ",eyelid_left_mm,eyelid_right_mm,mouth_width_mm,mouth_height_mm";
  h += ",timestamp_us,confidence,shape_registered,tx_std_mm,ty_std_mm,tz_std_mm,qw,qx,qy,qz";
  for (int i = 0; i < FT_AU_COUNT; ++i) h += std::string(",") + ft_au_name(i) + "_std";
  h += ",detected,latency_us";
  return h;
}

StateCsvWriter::StateCsvWriter(const std::string& path) : path_(path) {
  if (path == "-") {
    file_ = stdout;
  } else {
    file_ = std::fopen(path.c_str(), "w");
    owns_file_ = true;
  }
  if (file_ == nullptr)
    throw Error(ft::Status::kIo, format("cannot open '%s' for writing: %s", path.c_str(), std::strerror(errno)));
  if (std::fprintf(file_, "%s\n", header().c_str()) < 0)
    throw Error(ft::Status::kIo, format("cannot write to '%s'", path_.c_str()));
}

StateCsvWriter::~StateCsvWriter() {
  if (owns_file_ && file_ != nullptr) std::fclose(file_);
}

void StateCsvWriter::write(const ft_state& s) {
  std::FILE* f = file_;
  int ok = std::fprintf(f, "%llu,%d,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f",
                        static_cast<unsigned long long>(s.frame_index), s.tracking,
                        static_cast<double>(s.rotation_deg[0]), static_cast<double>(s.rotation_deg[1]),
                        static_cast<double>(s.rotation_deg[2]), static_cast<double>(s.translation_mm[0]),
                        static_cast<double>(s.translation_mm[1]), static_cast<double>(s.translation_mm[2]),
                        static_cast<double>(s.rotation_std_deg[0]), static_cast<double>(s.rotation_std_deg[1]),
                        static_cast<double>(s.rotation_std_deg[2]));
  for (float v : s.au) ok |= std::fprintf(f, ",%.4f", static_cast<double>(v));
  ok |= std::fprintf(f, ",%.3f,%.3f,%.3f,%.3f", static_cast<double>(s.eyelid_mm[0]),
                     static_cast<double>(s.eyelid_mm[1]), static_cast<double>(s.mouth_width_mm),
                     static_cast<double>(s.mouth_height_mm));
  ok |= std::fprintf(f, ",%lld,%.4f,%d", static_cast<long long>(s.timestamp_us),
                     static_cast<double>(s.confidence), s.shape_registered);
  for (float v : s.translation_std_mm) ok |= std::fprintf(f, ",%.3f", static_cast<double>(v));
  for (float v : s.quaternion) ok |= std::fprintf(f, ",%.6f", static_cast<double>(v));
  for (float v : s.au_std) ok |= std::fprintf(f, ",%.4f", static_cast<double>(v));
  ok |= std::fprintf(f, ",%d,%lld\n", s.detected, static_cast<long long>(s.latency_us));
  if (ok < 0) throw Error(ft::Status::kIo, format("cannot write to '%s'", path_.c_str()));
}

void StateCsvWriter::flush() {
  if (std::fflush(file_) != 0) throw Error(ft::Status::kIo, format("cannot write to '%s'", path_.c_str()));
}

}  // namespace ft::cli
