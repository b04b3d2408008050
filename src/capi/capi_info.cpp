// Exported functions that need no handle: version, status text, AU names,
// struct sizes (which the bindings check at load time).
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

FT_API size_t ft_struct_size(int32_t which) {
  switch (which) {
    case FT_STRUCT_FRAME: return sizeof(ft_frame);
    case FT_STRUCT_CONFIG: return sizeof(ft_config);
    case FT_STRUCT_STATE: return sizeof(ft_state);
    case FT_STRUCT_LANDMARKS: return sizeof(ft_landmarks);
    case FT_STRUCT_STATS: return sizeof(ft_stats);
    case FT_STRUCT_CAMERA_CONFIG: return sizeof(ft_camera_config);
    case FT_STRUCT_CAMERA_INFO: return sizeof(ft_camera_info);
    case FT_STRUCT_MOUSE_CONFIG: return sizeof(ft_mouse_config);
    case FT_STRUCT_MOUSE_EVENT: return sizeof(ft_mouse_event);
    case FT_STRUCT_BLENDSHAPES: return sizeof(ft_blendshapes);
    case FT_STRUCT_SENDER_CONFIG: return sizeof(ft_sender_config);
    case FT_STRUCT_SENDER_INFO: return sizeof(ft_sender_info);
    default: return 0;
  }
}

}  // extern "C"
