#include "cli/state_csv_reader.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "common/error.h"

namespace ft::cli {

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

StateCsvReader::StateCsvReader(const std::string& path) : path_(path), in_(path) {
  if (!in_) throw Error(ft::Status::kIo, format("cannot read the states file '%s'", path.c_str()));
  std::string header;
  std::getline(in_, header);
  std::vector<std::string> names = split_cells(header);
  for (size_t i = 0; i < names.size(); ++i) columns_[names[i]] = i;
  for (const char* required : {"frame", "yaw", "pitch", "roll"})
    if (columns_.count(required) == 0)
      throw Error(ft::Status::kInvalidArgument,
                  format("%s: no '%s' column: not a STATES.csv file", path.c_str(), required));
}

float StateCsvReader::number(const std::vector<std::string>& cells, const std::string& column,
                             float fallback) const {
  auto it = columns_.find(column);
  if (it == columns_.end() || it->second >= cells.size() || cells[it->second].empty()) return fallback;
  const std::string& cell = cells[it->second];
  char* end = nullptr;
  float v = std::strtof(cell.c_str(), &end);
  if (end == cell.c_str() || *end != '\0' || !std::isfinite(v))
    throw Error(ft::Status::kInvalidArgument, format("%s line %zu, column %s: '%s' is not a number", path_.c_str(),
                                                line_no_, column.c_str(), cell.c_str()));
  return v;
}

bool StateCsvReader::next(ft_state& out) {
  std::string line;
  do {
    if (!std::getline(in_, line)) return false;
    ++line_no_;
  } while (line.empty());
  std::vector<std::string> cells = split_cells(line);
  ft_state s;
  std::memset(&s, 0, sizeof(s));
  s.struct_size = sizeof(s);
  s.frame_index = static_cast<uint64_t>(number(cells, "frame", 0));
  s.tracking = static_cast<int32_t>(number(cells, "tracking", FT_TRACKING_TRACKING));
  auto it = columns_.find("timestamp_us");  // too large for a float's precision
  if (it != columns_.end() && it->second < cells.size())
    s.timestamp_us = std::strtoll(cells[it->second].c_str(), nullptr, 10);
  s.confidence = number(cells, "confidence", s.tracking == FT_TRACKING_TRACKING ? 1.0f : 0.0f);
  const char* angles[3] = {"yaw", "pitch", "roll"};
  const char* position[3] = {"tx_mm", "ty_mm", "tz_mm"};
  for (int i = 0; i < 3; ++i) {
    s.rotation_deg[i] = number(cells, angles[i], 0);
    s.translation_mm[i] = number(cells, position[i], 0);
  }
  const char* quaternion[4] = {"qw", "qx", "qy", "qz"};
  for (int i = 0; i < 4; ++i) s.quaternion[i] = number(cells, quaternion[i], 0);
  bool pose_columns_only = columns_.count("qw") == 0;  // e.g. TRUTH.csv: every row has a pose
  if (pose_columns_only && s.tracking == FT_TRACKING_TRACKING) s.quaternion[0] = 1.0f;
  for (int i = 0; i < FT_AU_COUNT; ++i) s.au[i] = number(cells, ft_au_name(i), 0);
  out = s;
  return true;
}

}  // namespace ft::cli
