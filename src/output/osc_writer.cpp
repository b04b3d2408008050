#include "output/osc_writer.h"

#include <cstring>

namespace ft {

void osc_append_string(std::vector<uint8_t>& out, const std::string& s) {
  out.insert(out.end(), s.begin(), s.end());
  size_t pad = 4 - (s.size() % 4);  // at least one NUL terminates it
  out.insert(out.end(), pad, 0);
}

void osc_append_int32(std::vector<uint8_t>& out, int32_t v) {
  uint32_t u = static_cast<uint32_t>(v);
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(u >> shift));
}

void osc_append_float(std::vector<uint8_t>& out, float v) {
  int32_t bits;
  std::memcpy(&bits, &v, sizeof(bits));
  osc_append_int32(out, bits);
}

OscMessage::OscMessage(const char* address) : address_(address) {}

OscMessage& OscMessage::add(int32_t v) {
  tags_ += 'i';
  osc_append_int32(args_, v);
  return *this;
}

OscMessage& OscMessage::add(float v) {
  tags_ += 'f';
  osc_append_float(args_, v);
  return *this;
}

OscMessage& OscMessage::add(const char* s) {
  tags_ += 's';
  osc_append_string(args_, s);
  return *this;
}

std::vector<uint8_t> OscMessage::bytes() const {
  std::vector<uint8_t> out;
  out.reserve(address_.size() + tags_.size() + args_.size() + 8);
  osc_append_string(out, address_);
  osc_append_string(out, tags_);
  out.insert(out.end(), args_.begin(), args_.end());
  return out;
}

OscBundle::OscBundle(uint64_t time_tag) {
  osc_append_string(bytes_, "#bundle");
  osc_append_int32(bytes_, static_cast<int32_t>(time_tag >> 32));
  osc_append_int32(bytes_, static_cast<int32_t>(time_tag & 0xffffffffu));
}

void OscBundle::add(const std::vector<uint8_t>& element) {
  osc_append_int32(bytes_, static_cast<int32_t>(element.size()));
  bytes_.insert(bytes_.end(), element.begin(), element.end());
  ++elements_;
}

}  // namespace ft
