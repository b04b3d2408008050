// Helpers for the append-only public structs (C ABI rule 2).
//
// Every public struct starts with uint32_t struct_size. Inputs must be at least
// the oldest layout the library knows; outputs are written only as far as the
// caller's struct_size covers, so an older caller's memory past its struct is
// never touched, and a newer caller's extra fields stay as it set them.
// Thread safety: pure functions.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstddef>
#include <cstring>

#include "common/error.h"
#include "facetrack.h"

namespace ft {

template <typename T>
void require_struct_size(const T* s, const char* type_name, size_t oldest_size = sizeof(T)) {
  if (s == nullptr) throw Error(Status::kNullPointer, format("%s pointer is NULL", type_name));
  if (s->struct_size < oldest_size)
    throw Error(Status::kStructSize,
                format("%s.struct_size is %u, smaller than the oldest known layout (%zu bytes); "
                       "initialise it with its _init function",
                       type_name, static_cast<unsigned>(s->struct_size), oldest_size));
}

// Reads a caller's input struct into a full-size local copy: fields the caller's
// (older) layout lacks keep the defaults already in `full`.
template <typename T>
void read_struct_prefix(const T& caller, T& full) {
  size_t n = std::min<size_t>(caller.struct_size, sizeof(T));
  std::memcpy(&full, &caller, n);
  full.struct_size = static_cast<uint32_t>(sizeof(T));
}

// Writes a full-size result into the caller's struct, only as far as it reaches.
template <typename T>
void write_struct_prefix(const T& full, T& caller) {
  uint32_t caller_size = caller.struct_size;
  size_t n = std::min<size_t>(caller_size, sizeof(T));
  std::memcpy(&caller, &full, n);
  caller.struct_size = caller_size;
}

// ft_state as 0.0 laid it out (up to shape_registered): the oldest layout
// ft_get_state and ft_mouse_update accept; later fields are appended.
constexpr size_t kOldestStateSize = offsetof(ft_state, detected);

}  // namespace ft
