// Helpers for mapping a public struct to a core one field by field, in either
// direction (src/capi/*_map.h).
//
// Represents: the conversions every mapping shares: 0/1 flags (the public
// int32_t, the core's bool), enums (a cast: every core enum mapped here has
// the public values, static_asserted in its *_map.h), same-length arrays, whole
// structs through a both-ways field copier, the C callbacks, and the
// compile-time check that a public struct ends at the field its mapping copies
// last.
// Thread safety: pure functions.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <type_traits>

namespace ft::field_map {

inline bool mapped(int32_t flag, bool*) { return flag != 0; }
inline int32_t mapped(bool flag, int32_t*) { return flag ? 1 : 0; }
template <typename Enum, typename = std::enable_if_t<std::is_enum_v<Enum>>>
Enum mapped(int32_t value, Enum*) {
  return static_cast<Enum>(value);
}
template <typename Enum, typename = std::enable_if_t<std::is_enum_v<Enum>>>
int32_t mapped(Enum value, int32_t*) {
  return static_cast<int32_t>(value);
}

// to = from, converted by the `mapped` overload for the pair of types.
template <typename From, typename To>
void assign(const From& from, To& to) {
  to = mapped(from, static_cast<To*>(nullptr));
}

// Same-typed arrays of the same length (a length mismatch does not compile).
template <typename T, size_t N>
void copy_array(const T (&from)[N], T (&to)[N]) {
  std::copy(from, from + N, to);
}
template <typename T, size_t N, size_t M>
void copy_array(const T (&from)[N][M], T (&to)[N][M]) {
  for (size_t i = 0; i < N; ++i) copy_array(from[i], to[i]);
}
// Arrays whose element types differ (flags): element by element through `mapped`.
template <typename From, typename To, size_t N>
void assign_array(const From (&from)[N], To (&to)[N]) {
  for (size_t i = 0; i < N; ++i) assign(from[i], to[i]);
}

// A public struct with every byte zero (padding too: states are copied and
// compared bytewise) and struct_size its full size.
template <typename T>
T blank_public() {
  T t;
  std::memset(&t, 0, sizeof(t));
  t.struct_size = static_cast<uint32_t>(sizeof(T));
  return t;
}

// A core struct from a public one, through copy(from, to) of every field.
template <typename Core, typename Public, typename CopyFields>
Core to_core(const Public& from, CopyFields copy) {
  Core to;
  copy(from, to);
  return to;
}

// A public struct (blank_public, then every field) from a core one.
template <typename Public, typename Core, typename CopyFields>
Public to_public(const Core& from, CopyFields copy) {
  Public to = blank_public<Public>();
  copy(from, to);
  return to;
}

// The user's C callback (null = none) as a core callback: each core value is
// mapped to its public struct, which the callback borrows for the call.
template <typename Core, typename Callback, typename ToPublic>
std::function<void(const Core&)> c_callback(Callback callback, void* user_data, ToPublic to_public_struct) {
  if (callback == nullptr) return {};
  return [callback, user_data, to_public_struct](const Core& value) {
    const auto mapped_value = to_public_struct(value);
    callback(&mapped_value, user_data);
  };
}

// True when the field at last_offset with last_size is the final one of T.
template <typename T>
constexpr bool ends_at(size_t last_offset, size_t last_size) {
  return sizeof(T) == (last_offset + last_size + alignof(T) - 1) / alignof(T) * alignof(T);
}

}  // namespace ft::field_map
