// ft::OscMessage / ft::OscBundle - OSC 1.0 encoding (the VMC protocol's wire format).
//
// Represents: one OSC message (address pattern, type tag string, arguments:
// int32 'i', float32 'f', string 's') and one bundle ("#bundle", a 64-bit
// NTP time tag, then each element as a big-endian int32 size + bytes).
// Strings are NUL-terminated and padded with NULs to a multiple of 4 bytes;
// numbers are big-endian (OSC 1.0 specification).
// Promises: bytes() is a complete, valid OSC packet.
// Thread safety: none (plain values).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ft {

class OscMessage {
 public:
  explicit OscMessage(const char* address);
  OscMessage& add(int32_t v);
  OscMessage& add(float v);
  OscMessage& add(const char* s);
  // The encoded message (address, ",tags", arguments).
  std::vector<uint8_t> bytes() const;

 private:
  std::string address_, tags_ = ",";
  std::vector<uint8_t> args_;
};

// The OSC "immediately" time tag (1).
constexpr uint64_t kOscImmediately = 1;

class OscBundle {
 public:
  explicit OscBundle(uint64_t time_tag = kOscImmediately);
  // Bytes the bundle would have with `element` added.
  size_t size_with(const std::vector<uint8_t>& element) const { return bytes_.size() + 4 + element.size(); }
  void add(const std::vector<uint8_t>& element);
  bool empty() const { return elements_ == 0; }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
  int elements_ = 0;
};

// Appends an OSC string (NUL-terminated, padded to 4) / big-endian values.
void osc_append_string(std::vector<uint8_t>& out, const std::string& s);
void osc_append_int32(std::vector<uint8_t>& out, int32_t v);
void osc_append_float(std::vector<uint8_t>& out, float v);

}  // namespace ft
