"""The thin layer: a 1:1 ctypes mirror of include/facetrack.h.

Everything here has the header's own names (ft_frame, ft_push_frame, FT_OK, ...)
so the C documentation applies as is. tests/bindings/test_header_consistency.py
parses the header and fails when anything below is missing or differs from it,
so keep this file in the header's order and append only.

Nothing is loaded at import time: load() finds the library, checks its version
and struct sizes, and binds the functions (see facetrack._loader).
"""
from ctypes import (CFUNCTYPE, POINTER, Structure, c_char, c_char_p, c_double, c_float,
                    c_int32, c_size_t, c_uint8, c_uint16, c_uint32, c_uint64, c_int64, c_void_p)

# ---------------------------------------------------------------- version
FT_VERSION_MAJOR = 0
FT_VERSION_MINOR = 2
FT_VERSION_PATCH = 0


def FT_MAKE_VERSION(major, minor, patch):
    return (major << 16) | (minor << 8) | patch


FT_VERSION = FT_MAKE_VERSION(FT_VERSION_MAJOR, FT_VERSION_MINOR, FT_VERSION_PATCH)

# ----------------------------------------------------------------- status
ft_status = c_int32
FT_OK = 0
FT_ERR_INVALID_ARGUMENT = -1
FT_ERR_UNSUPPORTED = -2
FT_ERR_OUT_OF_MEMORY = -3
FT_ERR_IO = -4
FT_ERR_BAD_MODEL = -5
FT_ERR_WRONG_STATE = -6
FT_ERR_DEVICE = -7
FT_ERR_INTERNAL = -8
FT_ERR_NULL_POINTER = -9
FT_ERR_STRUCT_SIZE = -10
FT_ERR_BAD_DIMENSIONS = -11
FT_ERR_BAD_STRIDE = -12
FT_ERR_UNSUPPORTED_FORMAT = -13
FT_ERR_NOT_FOUND = -14
FT_ERR_PERMISSION = -15
FT_ERR_BUSY = -16
FT_ERR_TIMEOUT = -17
FT_ERR_DEVICE_GONE = -18

# ------------------------------------------------------------- pixel data
FT_PIXEL_GRAY8 = 0
FT_PIXEL_RGB24 = 1
FT_PIXEL_BGR24 = 2
FT_PIXEL_RGBA32 = 3
FT_PIXEL_BGRA32 = 4
FT_PIXEL_YUYV = 5
FT_PIXEL_NV12 = 6
FT_PIXEL_I420 = 7

FT_MAX_DIMENSION = 16384


class ft_frame(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("data", c_void_p),
        ("width", c_int32),
        ("height", c_int32),
        ("stride", c_int32),
        ("format", c_int32),
        ("timestamp_us", c_int64),
    ]


# ----------------------------------------------------------------- config
FT_MOTION_ZERO_ORDER = 0
FT_MOTION_CONSTANT_VELOCITY = 1

FT_THREADING_SYNC = 0
FT_THREADING_ASYNC = 1


class ft_config(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("landmark_model_path", c_char_p),
        ("face_model_path", c_char_p),
        ("detector_path", c_char_p),
        ("focal_length_px", c_float),
        ("principal_x", c_float),
        ("principal_y", c_float),
        ("interpupillary_mm", c_float),
        ("motion_model", c_int32),
        ("fading_alpha", c_float),
        ("robust_landmarks", c_int32),
        ("registration_frames", c_int32),
        ("min_confidence", c_float),
        ("min_face_px", c_int32),
        ("threading", c_int32),
        ("landmark_views", c_int32),
    ]


# ------------------------------------------------------------------ state
FT_AU_UPPER_LIP_RAISER = 0
FT_AU_JAW_DROP = 1
FT_AU_LIP_STRETCHER = 2
FT_AU_BROW_LOWERER = 3
FT_AU_LIP_CORNER_DEPRESSOR = 4
FT_AU_OUTER_BROW_RAISER = 5
FT_AU_EYES_CLOSED = 6
FT_AU_LID_TIGHTENER = 7
FT_AU_NOSE_WRINKLER = 8
FT_AU_LIP_PRESSER = 9
FT_AU_UPPER_LID_RAISER = 10
FT_AU_LEFT_EYE_CLOSED = 11
FT_AU_RIGHT_EYE_CLOSED = 12
FT_AU_COUNT = 13

FT_LANDMARK_COUNT = 68
FT_EYE_CLOSED_AT = 0.6

FT_TRACKING_NONE = 0
FT_TRACKING_SEARCHING = 1
FT_TRACKING_TRACKING = 2


class ft_state(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("frame_index", c_uint64),
        ("timestamp_us", c_int64),
        ("tracking", c_int32),
        ("confidence", c_float),
        ("rotation_deg", c_float * 3),
        ("quaternion", c_float * 4),
        ("translation_mm", c_float * 3),
        ("rotation_std_deg", c_float * 3),
        ("translation_std_mm", c_float * 3),
        ("au", c_float * FT_AU_COUNT),
        ("au_std", c_float * FT_AU_COUNT),
        ("eyelid_mm", c_float * 2),
        ("mouth_width_mm", c_float),
        ("mouth_height_mm", c_float),
        ("landmarks", (c_float * 2) * FT_LANDMARK_COUNT),
        ("face_box", c_float * 4),
        ("shape_registered", c_int32),
        ("detected", c_int32),
        ("latency_us", c_int64),
        ("camera_status", c_int32),
        # appended in 0.2.0
        ("eye_closed_now", c_int32 * 2),
        ("blink_count", c_uint32 * 2),
        ("last_closure_start_us", c_int64 * 2),
        ("last_closure_ms", c_float * 2),
        ("landmark_visible", c_uint8 * FT_LANDMARK_COUNT),
    ]


# ---------------------------------------------------------------- tracker
class ft_tracker(Structure):
    """Opaque: only ever used through POINTER(ft_tracker)."""


FT_JAW_OUTLINE = 0
FT_JAW_SURFACE = 1


class ft_landmarks(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("count", c_int32),
        ("points", (c_float * 2) * FT_LANDMARK_COUNT),
        ("image_width", c_int32),
        ("image_height", c_int32),
        ("timestamp_us", c_int64),
        # appended in 0.2.0
        ("jaw_convention", c_int32),
    ]


ft_state_callback = CFUNCTYPE(None, POINTER(ft_state), c_void_p)


class ft_stats(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("frames_processed", c_uint64),
        ("frames_dropped", c_uint64),
        ("detections", c_uint64),
        ("convert_ms", c_double),
        ("detect_ms", c_double),
        ("landmarks_ms", c_double),
        ("kernel_ms", c_double),
        ("total_ms", c_double),
        ("last_latency_us", c_int64),
        ("mean_latency_us", c_double),
        ("sender_frames_sent", c_uint64),
        ("sender_frames_skipped", c_uint64),
        ("sender_frames_replaced", c_uint64),
        ("sender_packets_sent", c_uint64),
        ("sender_send_errors", c_uint64),
        ("sender_bytes_sent", c_uint64),
    ]


# ----------------------------------------------------------------- camera
FT_CAMERA_NONE = 0
FT_CAMERA_STREAMING = 1
FT_CAMERA_RECONNECTING = 2

FT_CAMERA_FORMAT_ANY = 0
FT_CAMERA_FORMAT_YUYV = 1
FT_CAMERA_FORMAT_MJPEG = 2


class ft_camera_config(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("device", c_char_p),
        ("index", c_int32),
        ("width", c_int32),
        ("height", c_int32),
        ("fps", c_int32),
        ("format", c_int32),
        ("exposure", c_int32),
        ("gain", c_int32),
        ("auto_exposure", c_int32),
        ("reconnect_interval_ms", c_int32),
        ("timeout_ms", c_int32),
    ]


class ft_camera_info(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("width", c_int32),
        ("height", c_int32),
        ("fps", c_float),
        ("format", c_int32),
        ("status", c_int32),
        ("card", c_char * 64),
        ("frames_captured", c_uint64),
        ("reconnects", c_uint32),
        ("last_fault", ft_status),
        ("fault_message", c_char * 160),
    ]


# ------------------------------------------------------------- head mouse
class ft_mouse(Structure):
    """Opaque: only ever used through POINTER(ft_mouse)."""


FT_MOUSE_SINK_POLL = 0
FT_MOUSE_SINK_UINPUT = 1
FT_MOUSE_SINK_HID = 2

FT_MOUSE_RELATIVE = 0
FT_MOUSE_ABSOLUTE = 1

FT_ACTION_NONE = 0
FT_ACTION_LEFT_CLICK = 1
FT_ACTION_RIGHT_CLICK = 2
FT_ACTION_DOUBLE_CLICK = 3
FT_ACTION_DRAG_TOGGLE = 4
FT_ACTION_PAUSE_TOGGLE = 5
FT_ACTION_RECENTER = 6

FT_MOUSE_BUTTON_LEFT = 1
FT_MOUSE_BUTTON_RIGHT = 2
FT_MOUSE_BUTTON_MIDDLE = 4


class ft_mouse_config(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("sink", c_int32),
        ("mode", c_int32),
        ("hid_path", c_char_p),
        ("hid_vendor_id", c_uint16),
        ("hid_product_id", c_uint16),
        ("screen_width", c_int32),
        ("screen_height", c_int32),
        ("dead_zone_deg", c_float),
        ("range_deg", c_float),
        ("exponent", c_float),
        ("max_speed_px_s", c_float),
        ("absolute_span_deg", c_float * 2),
        ("smoothing", c_float),
        ("auto_recenter_s", c_float),
        ("min_confidence", c_float),
        ("dwell_ms", c_int32),
        ("dwell_radius_px", c_float),
        ("dwell_action", c_int32),
        ("long_blink_ms", c_int32),
        ("long_blink_action", c_int32),
        ("wink_ms", c_int32),
        ("wink_left_action", c_int32),
        ("wink_right_action", c_int32),
        ("mouth_open_ms", c_int32),
        ("mouth_open_action", c_int32),
        ("eye_closed_on", c_float),
        ("eye_closed_off", c_float),
        ("mouth_open_on", c_float),
        ("mouth_open_off", c_float),
    ]


class ft_mouse_event(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("dx", c_int32),
        ("dy", c_int32),
        ("x", c_int32),
        ("y", c_int32),
        ("buttons", c_uint32),
        ("clicks", c_uint32),
        ("frozen", c_int32),
        ("paused", c_int32),
        ("gesture", c_int32),
    ]


ft_mouse_callback = CFUNCTYPE(None, POINTER(ft_mouse_event), c_void_p)

# ------------------------------------------------------------ blendshapes
FT_BLENDSHAPE_COUNT = 52
FT_BLENDSHAPE_NEUTRAL_FRAMES = 30
FT_BS_EYE_BLINK_LEFT = 0
FT_BS_EYE_LOOK_DOWN_LEFT = 1
FT_BS_EYE_LOOK_IN_LEFT = 2
FT_BS_EYE_LOOK_OUT_LEFT = 3
FT_BS_EYE_LOOK_UP_LEFT = 4
FT_BS_EYE_SQUINT_LEFT = 5
FT_BS_EYE_WIDE_LEFT = 6
FT_BS_EYE_BLINK_RIGHT = 7
FT_BS_EYE_LOOK_DOWN_RIGHT = 8
FT_BS_EYE_LOOK_IN_RIGHT = 9
FT_BS_EYE_LOOK_OUT_RIGHT = 10
FT_BS_EYE_LOOK_UP_RIGHT = 11
FT_BS_EYE_SQUINT_RIGHT = 12
FT_BS_EYE_WIDE_RIGHT = 13
FT_BS_JAW_FORWARD = 14
FT_BS_JAW_LEFT = 15
FT_BS_JAW_RIGHT = 16
FT_BS_JAW_OPEN = 17
FT_BS_MOUTH_CLOSE = 18
FT_BS_MOUTH_FUNNEL = 19
FT_BS_MOUTH_PUCKER = 20
FT_BS_MOUTH_LEFT = 21
FT_BS_MOUTH_RIGHT = 22
FT_BS_MOUTH_SMILE_LEFT = 23
FT_BS_MOUTH_SMILE_RIGHT = 24
FT_BS_MOUTH_FROWN_LEFT = 25
FT_BS_MOUTH_FROWN_RIGHT = 26
FT_BS_MOUTH_DIMPLE_LEFT = 27
FT_BS_MOUTH_DIMPLE_RIGHT = 28
FT_BS_MOUTH_STRETCH_LEFT = 29
FT_BS_MOUTH_STRETCH_RIGHT = 30
FT_BS_MOUTH_ROLL_LOWER = 31
FT_BS_MOUTH_ROLL_UPPER = 32
FT_BS_MOUTH_SHRUG_LOWER = 33
FT_BS_MOUTH_SHRUG_UPPER = 34
FT_BS_MOUTH_PRESS_LEFT = 35
FT_BS_MOUTH_PRESS_RIGHT = 36
FT_BS_MOUTH_LOWER_DOWN_LEFT = 37
FT_BS_MOUTH_LOWER_DOWN_RIGHT = 38
FT_BS_MOUTH_UPPER_UP_LEFT = 39
FT_BS_MOUTH_UPPER_UP_RIGHT = 40
FT_BS_BROW_DOWN_LEFT = 41
FT_BS_BROW_DOWN_RIGHT = 42
FT_BS_BROW_INNER_UP = 43
FT_BS_BROW_OUTER_UP_LEFT = 44
FT_BS_BROW_OUTER_UP_RIGHT = 45
FT_BS_CHEEK_PUFF = 46
FT_BS_CHEEK_SQUINT_LEFT = 47
FT_BS_CHEEK_SQUINT_RIGHT = 48
FT_BS_NOSE_SNEER_LEFT = 49
FT_BS_NOSE_SNEER_RIGHT = 50
FT_BS_TONGUE_OUT = 51


class ft_blendshapes(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("frame_index", c_uint64),
        ("valid", c_int32),
        ("neutral_ready", c_int32),
        ("neutral_frames", c_int32),
        ("values", c_float * FT_BLENDSHAPE_COUNT),
    ]


# ---------------------------------------------------------------- senders
FT_SENDER_VMC = 1
FT_SENDER_OPENTRACK = 2
FT_SENDER_OSF = 3


class ft_sender_config(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("url", c_char_p),
        ("max_rate_hz", c_float),
        ("vmc_arkit_names", c_int32),
        ("vmc_vrm_names", c_int32),
    ]


class ft_sender_info(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("protocol", c_int32),
        ("address", c_char * 64),
        ("frames_sent", c_uint64),
        ("frames_skipped", c_uint64),
        ("packets_sent", c_uint64),
        ("send_errors", c_uint64),
        ("bytes_sent", c_uint64),
        ("last_error", ft_status),
        ("error_message", c_char * 160),
    ]


# ----------------------------------------------------------- struct sizes
FT_STRUCT_FRAME = 0
FT_STRUCT_CONFIG = 1
FT_STRUCT_STATE = 2
FT_STRUCT_LANDMARKS = 3
FT_STRUCT_STATS = 4
FT_STRUCT_CAMERA_CONFIG = 5
FT_STRUCT_CAMERA_INFO = 6
FT_STRUCT_MOUSE_CONFIG = 7
FT_STRUCT_MOUSE_EVENT = 8
FT_STRUCT_BLENDSHAPES = 9
FT_STRUCT_SENDER_CONFIG = 10
FT_STRUCT_SENDER_INFO = 11
FT_STRUCT_COUNT = 12

# The struct each ft_struct_id names: checked against ft_struct_size at load.
STRUCT_IDS = {
    FT_STRUCT_FRAME: ft_frame,
    FT_STRUCT_CONFIG: ft_config,
    FT_STRUCT_STATE: ft_state,
    FT_STRUCT_LANDMARKS: ft_landmarks,
    FT_STRUCT_STATS: ft_stats,
    FT_STRUCT_CAMERA_CONFIG: ft_camera_config,
    FT_STRUCT_CAMERA_INFO: ft_camera_info,
    FT_STRUCT_MOUSE_CONFIG: ft_mouse_config,
    FT_STRUCT_MOUSE_EVENT: ft_mouse_event,
    FT_STRUCT_BLENDSHAPES: ft_blendshapes,
    FT_STRUCT_SENDER_CONFIG: ft_sender_config,
    FT_STRUCT_SENDER_INFO: ft_sender_info,
}

# ------------------------------------------------------------- functions
_tracker_p = POINTER(ft_tracker)
_mouse_p = POINTER(ft_mouse)

# name -> (restype, argtypes), in header order. `required` functions must be
# exported for the binding to load at all; the others may be absent from a
# library built without that stage and fail with FT_ERR_UNSUPPORTED when called.
PROTOTYPES = {
    "ft_version": (c_uint32, []),
    "ft_status_string": (c_char_p, [ft_status]),
    "ft_last_error": (c_char_p, []),
    "ft_frame_init": (None, [POINTER(ft_frame)]),
    "ft_config_init": (None, [POINTER(ft_config)]),
    "ft_au_name": (c_char_p, [c_int32]),
    "ft_create": (ft_status, [POINTER(ft_config), POINTER(_tracker_p)]),
    "ft_destroy": (None, [_tracker_p]),
    "ft_tracker_error": (c_char_p, [_tracker_p]),
    "ft_push_frame": (ft_status, [_tracker_p, POINTER(ft_frame)]),
    "ft_get_state": (ft_status, [_tracker_p, POINTER(ft_state)]),
    "ft_reset_registration": (ft_status, [_tracker_p]),
    "ft_reset": (ft_status, [_tracker_p]),
    "ft_landmarks_init": (None, [POINTER(ft_landmarks)]),
    "ft_push_landmarks": (ft_status, [_tracker_p, POINTER(ft_landmarks)]),
    "ft_set_state_callback": (ft_status, [_tracker_p, ft_state_callback, c_void_p]),
    "ft_get_stats": (ft_status, [_tracker_p, POINTER(ft_stats)]),
    "ft_camera_config_init": (None, [POINTER(ft_camera_config)]),
    "ft_camera_open": (ft_status, [_tracker_p, POINTER(ft_camera_config)]),
    "ft_camera_close": (ft_status, [_tracker_p]),
    "ft_camera_get_info": (ft_status, [_tracker_p, POINTER(ft_camera_info)]),
    "ft_mouse_config_init": (None, [POINTER(ft_mouse_config)]),
    "ft_mouse_create": (ft_status, [_tracker_p, POINTER(ft_mouse_config), POINTER(_mouse_p)]),
    "ft_mouse_destroy": (None, [_mouse_p]),
    "ft_mouse_recenter": (ft_status, [_mouse_p]),
    "ft_mouse_update": (ft_status, [_mouse_p, POINTER(ft_state), POINTER(ft_mouse_event)]),
    "ft_mouse_set_callback": (ft_status, [_mouse_p, ft_mouse_callback, c_void_p]),
    "ft_mouse_error": (c_char_p, [_mouse_p]),
    "ft_blendshape_name": (c_char_p, [c_int32]),
    "ft_blendshape_observed": (c_int32, [c_int32]),
    "ft_get_blendshapes": (ft_status, [_tracker_p, POINTER(ft_blendshapes)]),
    "ft_capture_neutral": (ft_status, [_tracker_p]),
    "ft_sender_config_init": (None, [POINTER(ft_sender_config)]),
    "ft_sender_check_url": (ft_status, [c_char_p]),
    "ft_sender_add": (ft_status, [_tracker_p, POINTER(ft_sender_config), POINTER(c_int32)]),
    "ft_sender_remove": (ft_status, [_tracker_p, c_int32]),
    "ft_sender_get_info": (ft_status, [_tracker_p, c_int32, POINTER(ft_sender_info)]),
    "ft_struct_size": (c_size_t, [c_int32]),
}

REQUIRED = ("ft_version", "ft_struct_size", "ft_status_string", "ft_last_error")
