// ft::Status - the core's failure kinds, independent of the C ABI.
//
// Represents: what went wrong, as the stages report it in ft::Error. The C ABI
// firewall (src/capi/status_map.h) maps each kind to the public ft_status code
// of the same meaning; the numeric values are those codes, checked there at
// compile time, so the mapping is a cast.
// Thread safety: a value type.
#pragma once

#include <cstdint>

namespace ft {

enum class Status : int32_t {
  kOk = 0,
  kInvalidArgument = -1,   // a value out of its documented range
  kUnsupported = -2,       // format or feature not supported (by this build or device)
  kOutOfMemory = -3,
  kIo = -4,                // file missing, unreadable or unwritable
  kBadModel = -5,          // model file malformed, wrong magic/version, bad checksum
  kWrongState = -6,        // call not valid now (e.g. camera already open)
  kDevice = -7,            // camera / uinput / HID device failure
  kInternal = -8,          // a bug
  kNullPointer = -9,       // a required pointer argument is null
  kStructSize = -10,       // struct_size below the oldest known layout
  kBadDimensions = -11,    // width/height <= 0, too large, or odd where even is needed
  kBadStride = -12,        // stride smaller than a row
  kUnsupportedFormat = -13,  // unknown pixel format value
  kNotFound = -14,         // device or file does not exist
  kPermission = -15,       // the OS refused access
  kBusy = -16,             // device in use by another process
  kTimeout = -17,          // no data from the device in time
  kDeviceGone = -18,       // device unplugged
};

}  // namespace ft
