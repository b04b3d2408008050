// NativeMethods: the thin 1:1 layer over include/facetrack.h.
//
// Every ft_* function, public struct, callback type and FT_* constant of the
// header, under the header's own names, so the C documentation applies as is.
// tests/bindings/test_header_consistency.py parses the header and this file and
// fails when anything is missing or differs (name, type, array length, order).
// Append only, in the header's order.
//
// Structs use MarshalAs ByValArray for fixed arrays (no unsafe code, so the file
// drops into a Unity Plugins folder or a Godot C# project without "allow unsafe").
// Functions returning const char* return IntPtr: the text is static or owned by
// the library, and a `string` return would make the marshaller free it.
// Thread safety: as documented per function in the header.
using System;
using System.Runtime.InteropServices;

namespace Facetrack
{
    [StructLayout(LayoutKind.Sequential)]
    public struct ft_frame
    {
        public uint struct_size;
        public IntPtr data;
        public int width;
        public int height;
        public int stride;
        public int format;
        public long timestamp_us;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_config
    {
        public uint struct_size;
        public IntPtr landmark_model_path;
        public IntPtr face_model_path;
        public IntPtr detector_path;
        public float focal_length_px;
        public float principal_x;
        public float principal_y;
        public float interpupillary_mm;
        public int motion_model;
        public float fading_alpha;
        public int robust_landmarks;
        public int registration_frames;
        public float min_confidence;
        public int min_face_px;
        public int threading;
        public int landmark_views;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_state
    {
        public uint struct_size;
        public ulong frame_index;
        public long timestamp_us;
        public int tracking;
        public float confidence;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public float[] rotation_deg;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 4)] public float[] quaternion;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public float[] translation_mm;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public float[] rotation_std_deg;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public float[] translation_std_mm;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 13)] public float[] au;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 13)] public float[] au_std;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 2)] public float[] eyelid_mm;
        public float mouth_width_mm;
        public float mouth_height_mm;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 136)] public float[] landmarks;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 4)] public float[] face_box;
        public int shape_registered;
        public int detected;
        public long latency_us;
        public int camera_status;
        // appended in 0.2.0
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 2)] public int[] eye_closed_now;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 2)] public uint[] blink_count;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 2)] public long[] last_closure_start_us;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 2)] public float[] last_closure_ms;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 68)] public byte[] landmark_visible;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_landmarks
    {
        public uint struct_size;
        public int count;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 136)] public float[] points;
        public int image_width;
        public int image_height;
        public long timestamp_us;
        // appended in 0.2.0
        public int jaw_convention;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_stats
    {
        public uint struct_size;
        public ulong frames_processed;
        public ulong frames_dropped;
        public ulong detections;
        public double convert_ms;
        public double detect_ms;
        public double landmarks_ms;
        public double kernel_ms;
        public double total_ms;
        public long last_latency_us;
        public double mean_latency_us;
        public ulong sender_frames_sent;
        public ulong sender_frames_skipped;
        public ulong sender_frames_replaced;
        public ulong sender_packets_sent;
        public ulong sender_send_errors;
        public ulong sender_bytes_sent;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_camera_config
    {
        public uint struct_size;
        public IntPtr device;
        public int index;
        public int width;
        public int height;
        public int fps;
        public int format;
        public int exposure;
        public int gain;
        public int auto_exposure;
        public int reconnect_interval_ms;
        public int timeout_ms;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_camera_info
    {
        public uint struct_size;
        public int width;
        public int height;
        public float fps;
        public int format;
        public int status;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 64)] public byte[] card;
        public ulong frames_captured;
        public uint reconnects;
        public int last_fault;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 160)] public byte[] fault_message;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_mouse_config
    {
        public uint struct_size;
        public int sink;
        public int mode;
        public IntPtr hid_path;
        public ushort hid_vendor_id;
        public ushort hid_product_id;
        public int screen_width;
        public int screen_height;
        public float dead_zone_deg;
        public float range_deg;
        public float exponent;
        public float max_speed_px_s;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 2)] public float[] absolute_span_deg;
        public float smoothing;
        public float auto_recenter_s;
        public float min_confidence;
        public int dwell_ms;
        public float dwell_radius_px;
        public int dwell_action;
        public int long_blink_ms;
        public int long_blink_action;
        public int wink_ms;
        public int wink_left_action;
        public int wink_right_action;
        public int mouth_open_ms;
        public int mouth_open_action;
        public float eye_closed_on;
        public float eye_closed_off;
        public float mouth_open_on;
        public float mouth_open_off;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_mouse_event
    {
        public uint struct_size;
        public int dx;
        public int dy;
        public int x;
        public int y;
        public uint buttons;
        public uint clicks;
        public int frozen;
        public int paused;
        public int gesture;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_blendshapes
    {
        public uint struct_size;
        public ulong frame_index;
        public int valid;
        public int neutral_ready;
        public int neutral_frames;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 52)] public float[] values;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_sender_config
    {
        public uint struct_size;
        public IntPtr url;
        public float max_rate_hz;
        public int vmc_arkit_names;
        public int vmc_vrm_names;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ft_sender_info
    {
        public uint struct_size;
        public int protocol;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 64)] public byte[] address;
        public ulong frames_sent;
        public ulong frames_skipped;
        public ulong packets_sent;
        public ulong send_errors;
        public ulong bytes_sent;
        public int last_error;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 160)] public byte[] error_message;
    }

    // Callbacks run on the library's processing thread.
    [UnmanagedFunctionPointer(CallingConvention.Cdecl)]
    public delegate void ft_state_callback(IntPtr state, IntPtr user_data);

    [UnmanagedFunctionPointer(CallingConvention.Cdecl)]
    public delegate void ft_mouse_callback(IntPtr @event, IntPtr user_data);

    public static class NativeMethods
    {
        // Resolved as libfacetrack.so (Linux), libfacetrack.dylib (macOS), facetrack.dll (Windows).
        public const string Lib = "facetrack";

        public const int FT_VERSION_MAJOR = 0;
        public const int FT_VERSION_MINOR = 2;
        public const int FT_VERSION_PATCH = 0;
        public const int FT_OK = 0;
        public const int FT_ERR_INVALID_ARGUMENT = -1;
        public const int FT_ERR_UNSUPPORTED = -2;
        public const int FT_ERR_OUT_OF_MEMORY = -3;
        public const int FT_ERR_IO = -4;
        public const int FT_ERR_BAD_MODEL = -5;
        public const int FT_ERR_WRONG_STATE = -6;
        public const int FT_ERR_DEVICE = -7;
        public const int FT_ERR_INTERNAL = -8;
        public const int FT_ERR_NULL_POINTER = -9;
        public const int FT_ERR_STRUCT_SIZE = -10;
        public const int FT_ERR_BAD_DIMENSIONS = -11;
        public const int FT_ERR_BAD_STRIDE = -12;
        public const int FT_ERR_UNSUPPORTED_FORMAT = -13;
        public const int FT_ERR_NOT_FOUND = -14;
        public const int FT_ERR_PERMISSION = -15;
        public const int FT_ERR_BUSY = -16;
        public const int FT_ERR_TIMEOUT = -17;
        public const int FT_ERR_DEVICE_GONE = -18;
        public const int FT_MAX_DIMENSION = 16384;
        public const int FT_AU_UPPER_LIP_RAISER = 0;
        public const int FT_AU_JAW_DROP = 1;
        public const int FT_AU_LIP_STRETCHER = 2;
        public const int FT_AU_BROW_LOWERER = 3;
        public const int FT_AU_LIP_CORNER_DEPRESSOR = 4;
        public const int FT_AU_OUTER_BROW_RAISER = 5;
        public const int FT_AU_EYES_CLOSED = 6;
        public const int FT_AU_LID_TIGHTENER = 7;
        public const int FT_AU_NOSE_WRINKLER = 8;
        public const int FT_AU_LIP_PRESSER = 9;
        public const int FT_AU_UPPER_LID_RAISER = 10;
        public const int FT_AU_LEFT_EYE_CLOSED = 11;
        public const int FT_AU_RIGHT_EYE_CLOSED = 12;
        public const int FT_AU_COUNT = 13;
        public const int FT_LANDMARK_COUNT = 68;
        public const int FT_MOUSE_BUTTON_LEFT = 1;
        public const int FT_MOUSE_BUTTON_RIGHT = 2;
        public const int FT_MOUSE_BUTTON_MIDDLE = 4;
        public const int FT_PIXEL_GRAY8 = 0;
        public const int FT_PIXEL_RGB24 = 1;
        public const int FT_PIXEL_BGR24 = 2;
        public const int FT_PIXEL_RGBA32 = 3;
        public const int FT_PIXEL_BGRA32 = 4;
        public const int FT_PIXEL_YUYV = 5;
        public const int FT_PIXEL_NV12 = 6;
        public const int FT_PIXEL_I420 = 7;
        public const int FT_MOTION_ZERO_ORDER = 0;
        public const int FT_MOTION_CONSTANT_VELOCITY = 1;
        public const int FT_THREADING_SYNC = 0;
        public const int FT_THREADING_ASYNC = 1;
        public const int FT_JAW_OUTLINE = 0;
        public const int FT_JAW_SURFACE = 1;
        public const int FT_TRACKING_NONE = 0;
        public const int FT_TRACKING_SEARCHING = 1;
        public const int FT_TRACKING_TRACKING = 2;
        public const int FT_CAMERA_NONE = 0;
        public const int FT_CAMERA_STREAMING = 1;
        public const int FT_CAMERA_RECONNECTING = 2;
        public const int FT_CAMERA_FORMAT_ANY = 0;
        public const int FT_CAMERA_FORMAT_YUYV = 1;
        public const int FT_CAMERA_FORMAT_MJPEG = 2;
        public const int FT_MOUSE_SINK_POLL = 0;
        public const int FT_MOUSE_SINK_UINPUT = 1;
        public const int FT_MOUSE_SINK_HID = 2;
        public const int FT_MOUSE_RELATIVE = 0;
        public const int FT_MOUSE_ABSOLUTE = 1;
        public const int FT_ACTION_NONE = 0;
        public const int FT_ACTION_LEFT_CLICK = 1;
        public const int FT_ACTION_RIGHT_CLICK = 2;
        public const int FT_ACTION_DOUBLE_CLICK = 3;
        public const int FT_ACTION_DRAG_TOGGLE = 4;
        public const int FT_ACTION_PAUSE_TOGGLE = 5;
        public const int FT_ACTION_RECENTER = 6;
        public const int FT_STRUCT_FRAME = 0;
        public const int FT_STRUCT_CONFIG = 1;
        public const int FT_STRUCT_STATE = 2;
        public const int FT_STRUCT_LANDMARKS = 3;
        public const int FT_STRUCT_STATS = 4;
        public const int FT_STRUCT_CAMERA_CONFIG = 5;
        public const int FT_STRUCT_CAMERA_INFO = 6;
        public const int FT_STRUCT_MOUSE_CONFIG = 7;
        public const int FT_BLENDSHAPE_COUNT = 52;
        public const int FT_BLENDSHAPE_NEUTRAL_FRAMES = 30;
        public const int FT_BS_EYE_BLINK_LEFT = 0;
        public const int FT_BS_EYE_LOOK_DOWN_LEFT = 1;
        public const int FT_BS_EYE_LOOK_IN_LEFT = 2;
        public const int FT_BS_EYE_LOOK_OUT_LEFT = 3;
        public const int FT_BS_EYE_LOOK_UP_LEFT = 4;
        public const int FT_BS_EYE_SQUINT_LEFT = 5;
        public const int FT_BS_EYE_WIDE_LEFT = 6;
        public const int FT_BS_EYE_BLINK_RIGHT = 7;
        public const int FT_BS_EYE_LOOK_DOWN_RIGHT = 8;
        public const int FT_BS_EYE_LOOK_IN_RIGHT = 9;
        public const int FT_BS_EYE_LOOK_OUT_RIGHT = 10;
        public const int FT_BS_EYE_LOOK_UP_RIGHT = 11;
        public const int FT_BS_EYE_SQUINT_RIGHT = 12;
        public const int FT_BS_EYE_WIDE_RIGHT = 13;
        public const int FT_BS_JAW_FORWARD = 14;
        public const int FT_BS_JAW_LEFT = 15;
        public const int FT_BS_JAW_RIGHT = 16;
        public const int FT_BS_JAW_OPEN = 17;
        public const int FT_BS_MOUTH_CLOSE = 18;
        public const int FT_BS_MOUTH_FUNNEL = 19;
        public const int FT_BS_MOUTH_PUCKER = 20;
        public const int FT_BS_MOUTH_LEFT = 21;
        public const int FT_BS_MOUTH_RIGHT = 22;
        public const int FT_BS_MOUTH_SMILE_LEFT = 23;
        public const int FT_BS_MOUTH_SMILE_RIGHT = 24;
        public const int FT_BS_MOUTH_FROWN_LEFT = 25;
        public const int FT_BS_MOUTH_FROWN_RIGHT = 26;
        public const int FT_BS_MOUTH_DIMPLE_LEFT = 27;
        public const int FT_BS_MOUTH_DIMPLE_RIGHT = 28;
        public const int FT_BS_MOUTH_STRETCH_LEFT = 29;
        public const int FT_BS_MOUTH_STRETCH_RIGHT = 30;
        public const int FT_BS_MOUTH_ROLL_LOWER = 31;
        public const int FT_BS_MOUTH_ROLL_UPPER = 32;
        public const int FT_BS_MOUTH_SHRUG_LOWER = 33;
        public const int FT_BS_MOUTH_SHRUG_UPPER = 34;
        public const int FT_BS_MOUTH_PRESS_LEFT = 35;
        public const int FT_BS_MOUTH_PRESS_RIGHT = 36;
        public const int FT_BS_MOUTH_LOWER_DOWN_LEFT = 37;
        public const int FT_BS_MOUTH_LOWER_DOWN_RIGHT = 38;
        public const int FT_BS_MOUTH_UPPER_UP_LEFT = 39;
        public const int FT_BS_MOUTH_UPPER_UP_RIGHT = 40;
        public const int FT_BS_BROW_DOWN_LEFT = 41;
        public const int FT_BS_BROW_DOWN_RIGHT = 42;
        public const int FT_BS_BROW_INNER_UP = 43;
        public const int FT_BS_BROW_OUTER_UP_LEFT = 44;
        public const int FT_BS_BROW_OUTER_UP_RIGHT = 45;
        public const int FT_BS_CHEEK_PUFF = 46;
        public const int FT_BS_CHEEK_SQUINT_LEFT = 47;
        public const int FT_BS_CHEEK_SQUINT_RIGHT = 48;
        public const int FT_BS_NOSE_SNEER_LEFT = 49;
        public const int FT_BS_NOSE_SNEER_RIGHT = 50;
        public const int FT_BS_TONGUE_OUT = 51;
        public const int FT_SENDER_VMC = 1;
        public const int FT_SENDER_OPENTRACK = 2;
        public const int FT_SENDER_OSF = 3;
        public const int FT_STRUCT_MOUSE_EVENT = 8;
        public const int FT_STRUCT_BLENDSHAPES = 9;
        public const int FT_STRUCT_SENDER_CONFIG = 10;
        public const int FT_STRUCT_SENDER_INFO = 11;
        public const int FT_STRUCT_COUNT = 12;

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern uint ft_version();

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern IntPtr ft_status_string(int status);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern IntPtr ft_last_error();

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern void ft_frame_init(ref ft_frame frame);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern void ft_config_init(ref ft_config config);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern IntPtr ft_au_name(int index);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_create(ref ft_config config, out TrackerHandle @out);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_create(IntPtr config, out TrackerHandle @out);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern void ft_destroy(IntPtr tracker);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern IntPtr ft_tracker_error(TrackerHandle tracker);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_push_frame(TrackerHandle tracker, ref ft_frame frame);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_get_state(TrackerHandle tracker, ref ft_state state);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_reset_registration(TrackerHandle tracker);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_reset(TrackerHandle tracker);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern void ft_landmarks_init(ref ft_landmarks landmarks);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_push_landmarks(TrackerHandle tracker, ref ft_landmarks landmarks);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_set_state_callback(TrackerHandle tracker, ft_state_callback callback,
                                                       IntPtr user_data);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_get_stats(TrackerHandle tracker, ref ft_stats stats);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern void ft_camera_config_init(ref ft_camera_config config);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_camera_open(TrackerHandle tracker, ref ft_camera_config config);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_camera_close(TrackerHandle tracker);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_camera_get_info(TrackerHandle tracker, ref ft_camera_info info);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern void ft_mouse_config_init(ref ft_mouse_config config);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_mouse_create(TrackerHandle tracker, ref ft_mouse_config config,
                                                 out MouseHandle @out);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_mouse_create(IntPtr tracker, ref ft_mouse_config config,
                                                 out MouseHandle @out);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern void ft_mouse_destroy(IntPtr mouse);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_mouse_recenter(MouseHandle mouse);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_mouse_update(MouseHandle mouse, ref ft_state state, ref ft_mouse_event @out);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_mouse_set_callback(MouseHandle mouse, ft_mouse_callback callback,
                                                       IntPtr user_data);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern IntPtr ft_mouse_error(MouseHandle mouse);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern IntPtr ft_blendshape_name(int index);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_blendshape_observed(int index);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_get_blendshapes(TrackerHandle tracker, ref ft_blendshapes @out);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_capture_neutral(TrackerHandle tracker);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern void ft_sender_config_init(ref ft_sender_config config);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_sender_check_url(string url);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_sender_add(TrackerHandle tracker, ref ft_sender_config config, out int out_id);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_sender_remove(TrackerHandle tracker, int id);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern int ft_sender_get_info(TrackerHandle tracker, int id, ref ft_sender_info info);

        [DllImport(Lib, CallingConvention = CallingConvention.Cdecl)]
        public static extern UIntPtr ft_struct_size(int which);
    }
}
