// Exported functions that need no handle: version, status text, AU names.
#include "facetrack.h"

extern "C" {

FT_API uint32_t ft_version(void) { return FT_VERSION; }

FT_API const char* ft_status_string(ft_status status) {
  switch (status) {
    case FT_OK: return "ok";
    case FT_ERR_INVALID_ARGUMENT: return "invalid argument";
    case FT_ERR_UNSUPPORTED: return "unsupported";
    case FT_ERR_OUT_OF_MEMORY: return "out of memory";
    case FT_ERR_IO: return "I/O error";
    case FT_ERR_BAD_MODEL: return "bad model file";
    case FT_ERR_WRONG_STATE: return "wrong state";
    case FT_ERR_DEVICE: return "device error";
    case FT_ERR_INTERNAL: return "internal error";
    case FT_ERR_NULL_POINTER: return "NULL pointer";
    case FT_ERR_STRUCT_SIZE: return "struct_size too small";
    case FT_ERR_BAD_DIMENSIONS: return "bad image dimensions";
    case FT_ERR_BAD_STRIDE: return "bad stride";
    case FT_ERR_UNSUPPORTED_FORMAT: return "unsupported pixel format";
    case FT_ERR_NOT_FOUND: return "not found";
    case FT_ERR_PERMISSION: return "permission denied";
    case FT_ERR_BUSY: return "device busy";
    case FT_ERR_TIMEOUT: return "timeout";
    case FT_ERR_DEVICE_GONE: return "device gone";
    default: return "unknown status";
  }
}

FT_API const char* ft_au_name(int32_t index) {
  static const char* const kNames[FT_AU_COUNT] = {
      "upper_lip_raiser", "jaw_drop",       "lip_stretcher",   "brow_lowerer",
      "lip_corner_depressor", "outer_brow_raiser", "eyes_closed", "lid_tightener",
      "nose_wrinkler",    "lip_presser",    "upper_lid_raiser", "left_eye_closed",
      "right_eye_closed"};
  if (index < 0 || index >= FT_AU_COUNT) return nullptr;
  return kNames[index];
}

}  // extern "C"
