// The C ABI's status codes for the core's failure kinds (ft::Status).
//
// Represents: the one place the public ft_status values meet the core's. Each
// ft::Status has the numeric value of the public code of the same meaning,
// checked here at compile time, so the mapping is a cast both ways.
// Thread safety: pure functions.
#pragma once

#include "common/status.h"
#include "facetrack.h"

namespace ft {

#define FT_STATUS_SAME(kind, code) static_assert(static_cast<ft_status>(Status::kind) == (code), #code)
FT_STATUS_SAME(kOk, FT_OK);
FT_STATUS_SAME(kInvalidArgument, FT_ERR_INVALID_ARGUMENT);
FT_STATUS_SAME(kUnsupported, FT_ERR_UNSUPPORTED);
FT_STATUS_SAME(kOutOfMemory, FT_ERR_OUT_OF_MEMORY);
FT_STATUS_SAME(kIo, FT_ERR_IO);
FT_STATUS_SAME(kBadModel, FT_ERR_BAD_MODEL);
FT_STATUS_SAME(kWrongState, FT_ERR_WRONG_STATE);
FT_STATUS_SAME(kDevice, FT_ERR_DEVICE);
FT_STATUS_SAME(kInternal, FT_ERR_INTERNAL);
FT_STATUS_SAME(kNullPointer, FT_ERR_NULL_POINTER);
FT_STATUS_SAME(kStructSize, FT_ERR_STRUCT_SIZE);
FT_STATUS_SAME(kBadDimensions, FT_ERR_BAD_DIMENSIONS);
FT_STATUS_SAME(kBadStride, FT_ERR_BAD_STRIDE);
FT_STATUS_SAME(kUnsupportedFormat, FT_ERR_UNSUPPORTED_FORMAT);
FT_STATUS_SAME(kNotFound, FT_ERR_NOT_FOUND);
FT_STATUS_SAME(kPermission, FT_ERR_PERMISSION);
FT_STATUS_SAME(kBusy, FT_ERR_BUSY);
FT_STATUS_SAME(kTimeout, FT_ERR_TIMEOUT);
FT_STATUS_SAME(kDeviceGone, FT_ERR_DEVICE_GONE);
#undef FT_STATUS_SAME

inline ft_status public_status(Status s) { return static_cast<ft_status>(s); }
inline Status core_status(ft_status s) { return static_cast<Status>(s); }

}  // namespace ft
