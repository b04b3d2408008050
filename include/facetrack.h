/*
 * facetrack.h - the one public header of facetrack, a real-time 3D face tracker
 * for one ordinary webcam. Pure C99; the C++ core stays behind it.
 *
 * Pipeline per frame: pixels -> 8-bit gray -> face detection (only when not
 * tracking) -> 68 landmarks (cascaded shape regression) -> Candide-3 fitted by an
 * Extended Kalman Filter -> ft_state (pose, animation units, metric measures,
 * and the standard deviation of each).
 *
 * ABI rules (see docs/design.md):
 *  - Handles are opaque. Destroy functions accept NULL.
 *  - Every public struct begins with uint32_t struct_size. Fill it with the
 *    matching *_init() function (or sizeof). Fields are only ever appended; the
 *    library writes only the fields the caller's struct_size covers.
 *  - Every call that can fail returns ft_status (0 = FT_OK, negative = error).
 *    On error the outputs are left untouched and a message is available from
 *    ft_last_error() (this thread) and, for calls on a handle, ft_tracker_error().
 *  - Input buffers are borrowed for the duration of a call; the library never
 *    hands out memory the caller must free. Strings in configs are copied.
 *
 * Coordinate conventions (used by every pose field):
 *  - Camera frame: OpenCV's. +X to the image right, +Y to the image bottom,
 *    +Z forward from the camera into the scene. Units: millimetres.
 *  - Image coordinates: pixels, 0-based, (0,0) is the centre of the top-left
 *    pixel, x to the right, y down.
 *  - Head frame (the Candide-3 model frame): +X toward the subject's own left,
 *    +Y up along the face, +Z out of the face (toward the camera when the
 *    subject looks straight into it). Left/right always mean the subject's own.
 *  - rotation_deg = {yaw, pitch, roll}, with the head-to-camera rotation
 *        R = R0 * Ry(yaw) * Rx(-pitch) * Rz(roll),   R0 = diag(1, -1, -1)
 *    where Rx, Ry, Rz are right-handed rotations about the head frame axes and
 *    R0 is the pose of a face looking straight into the camera.
 *      yaw   > 0: the subject turns to their own left (nose moves to image right);
 *      pitch > 0: the subject looks up (chin up, nose moves up in the image);
 *      roll  > 0: the head tilts toward the subject's right shoulder, which is
 *                 counter-clockwise in the (unmirrored) image.
 *  - quaternion = {w, x, y, z} of the same R (unit, w >= 0).
 *  - translation_mm = position of the head-frame origin (the Candide-3 model
 *    origin, see docs/kernel.md) in the camera frame. Its scale
 *    comes from the registered face size, so it is only as metric as
 *    ft_config.interpupillary_mm is right for the user.
 */
#ifndef FACETRACK_H
#define FACETRACK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- export */
#if defined(FT_STATIC_DEFINE)
#  define FT_API
#elif defined(_WIN32)
#  if defined(FT_BUILDING_LIBRARY)
#    define FT_API __declspec(dllexport)
#  else
#    define FT_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__) || defined(__clang__)
#  define FT_API __attribute__((visibility("default")))
#else
#  define FT_API
#endif

/* --------------------------------------------------------------- version */
#define FT_VERSION_MAJOR 0
#define FT_VERSION_MINOR 2
#define FT_VERSION_PATCH 0
#define FT_MAKE_VERSION(major, minor, patch) \
  ((uint32_t)(((uint32_t)(major) << 16) | ((uint32_t)(minor) << 8) | (uint32_t)(patch)))
#define FT_VERSION FT_MAKE_VERSION(FT_VERSION_MAJOR, FT_VERSION_MINOR, FT_VERSION_PATCH)

/* (major << 16) | (minor << 8) | patch of the library actually loaded.
 * Thread safety: any thread, any time. */
FT_API uint32_t ft_version(void);

/* ---------------------------------------------------------------- status */
/* Values are frozen once released; new codes are only appended. */
typedef int32_t ft_status;
#define FT_OK                       0
#define FT_ERR_INVALID_ARGUMENT    (-1)  /* a value out of its documented range */
#define FT_ERR_UNSUPPORTED         (-2)  /* format or feature not supported (by this build or device) */
#define FT_ERR_OUT_OF_MEMORY       (-3)
#define FT_ERR_IO                  (-4)  /* file missing, unreadable or unwritable */
#define FT_ERR_BAD_MODEL           (-5)  /* model file malformed, wrong magic/version, bad checksum */
#define FT_ERR_WRONG_STATE         (-6)  /* call not valid now (e.g. camera already open) */
#define FT_ERR_DEVICE              (-7)  /* camera / uinput / HID device failure */
#define FT_ERR_INTERNAL            (-8)  /* a bug: please report it with the message */
#define FT_ERR_NULL_POINTER        (-9)  /* a required pointer argument is NULL */
#define FT_ERR_STRUCT_SIZE         (-10) /* struct_size below the oldest known layout */
#define FT_ERR_BAD_DIMENSIONS      (-11) /* width/height <= 0, too large, or odd where even is needed */
#define FT_ERR_BAD_STRIDE          (-12) /* stride smaller than a row */
#define FT_ERR_UNSUPPORTED_FORMAT  (-13) /* unknown pixel format value */
#define FT_ERR_NOT_FOUND           (-14) /* device or file does not exist */
#define FT_ERR_PERMISSION          (-15) /* the OS refused access (device or file) */
#define FT_ERR_BUSY                (-16) /* device in use by another process */
#define FT_ERR_TIMEOUT             (-17) /* no data from the device in time */
#define FT_ERR_DEVICE_GONE         (-18) /* device unplugged */

/* Static English text for a status code ("unknown status" for unknown codes).
 * Thread safety: any thread, any time. */
FT_API const char *ft_status_string(ft_status status);

/* Message of the last failed call made on this thread (thread-local; covers
 * failures before a handle exists). "" when none. Valid until the next failing
 * call on this thread. Thread safety: any thread. */
FT_API const char *ft_last_error(void);

/* ----------------------------------------------------------- pixel data */
typedef enum ft_pixel_format {
  FT_PIXEL_GRAY8 = 0,   /* 1 byte per pixel */
  FT_PIXEL_RGB24 = 1,   /* R, G, B */
  FT_PIXEL_BGR24 = 2,   /* B, G, R (OpenCV's default) */
  FT_PIXEL_RGBA32 = 3,  /* R, G, B, A */
  FT_PIXEL_BGRA32 = 4,  /* B, G, R, A */
  FT_PIXEL_YUYV = 5,    /* packed 4:2:2, Y0 U Y1 V; width must be even */
  FT_PIXEL_NV12 = 6,    /* Y plane, then interleaved UV plane at half size; even width and height */
  FT_PIXEL_I420 = 7     /* Y plane, then U, then V planes at half size; even width and height */
} ft_pixel_format;

/* Largest accepted width or height, in pixels. */
#define FT_MAX_DIMENSION 16384

/* One image, borrowed for the duration of ft_push_frame.
 * stride = bytes per row of the first plane (>= width * bytes per pixel). For
 * NV12 the UV plane follows the Y plane contiguously (height rows of stride
 * bytes) with the same stride; for I420 the U then V planes follow contiguously
 * with stride/2 bytes per row. data must hold all planes. */
typedef struct ft_frame {
  uint32_t struct_size;  /* sizeof(ft_frame) or from ft_frame_init */
  const void *data;
  int32_t width, height, stride;
  int32_t format;        /* ft_pixel_format */
  int64_t timestamp_us;  /* capture time, microseconds, any epoch; 0 = use the arrival time */
} ft_frame;

/* Sets struct_size and zeroes the rest. Thread safety: any thread. */
FT_API void ft_frame_init(ft_frame *frame);

/* --------------------------------------------------------------- config */
typedef enum ft_motion_model {
  FT_MOTION_ZERO_ORDER = 0,        /* the paper's model (eq. 14-15): state constant between frames */
  FT_MOTION_CONSTANT_VELOCITY = 1  /* pose velocity in the state: less lag for the same jitter */
} ft_motion_model;

typedef enum ft_threading {
  FT_THREADING_SYNC = 0,  /* ft_push_frame processes the frame before it returns */
  FT_THREADING_ASYNC = 1  /* ft_push_frame hands the frame to a worker; newest frame wins */
} ft_threading;

typedef struct ft_config {
  uint32_t struct_size;
  /* Model files; NULL = the bundled defaults (found next to the library, in
   * the install prefix's share/facetrack, or in $FACETRACK_MODEL_DIR). */
  const char *landmark_model_path;  /* SDM landmark model (.ftlm) */
  const char *face_model_path;      /* Candide-3 .wfm */
  const char *detector_path;        /* OpenCV cascade XML */
  /* Camera intrinsics in pixels; 0 = derive from the image size
   * (focal = image width, principal point = image centre). */
  float focal_length_px;
  float principal_x, principal_y;
  /* The user's interpupillary distance in mm: sets the metric scale. Default 63. */
  float interpupillary_mm;
  /* Filter tunables. */
  int32_t motion_model;         /* ft_motion_model, default FT_MOTION_ZERO_ORDER */
  float fading_alpha;           /* fading-memory factor of the prediction (paper eq. 15c), default 1.01 */
  int32_t robust_landmarks;     /* 1 = down-weight outlier landmarks (default 0: the paper's filter) */
  int32_t registration_frames;  /* at most this many frames before the person's shape is frozen (earlier once it has converged; a still head teaches it on its first 10 frames, then only new views of the head do), default 60 */
  /* Landmark tracking: below this confidence (0..1) tracking is declared lost. Default 0.5. */
  float min_confidence;
  /* Smallest face searched by the detector, in pixels. Default 60. */
  int32_t min_face_px;
  int32_t threading;            /* ft_threading, default FT_THREADING_SYNC */
  /* appended in 0.2.0 */
  /* Landmark views per frame: 1 (default) = one fit (a tracked frame: one
   * cascade from the previous frame's shape); 2 = also the mirrored view on
   * every frame, tracked or (re)detected (a second fit on the face flipped
   * left-right, the two averaged). 2 roughly doubles the landmark time (about
   * 0.25 ms more per frame on one core) for lower landmark error and eyelids
   * read more reliably, e.g. for eye-closure clicks (docs/landmarks.md, "Two
   * views when tracking"). */
  int32_t landmark_views;
} ft_config;

/* Sets struct_size and every default. Thread safety: any thread. */
FT_API void ft_config_init(ft_config *config);

/* ---------------------------------------------------------------- state */
/* Animation units, indices into ft_state.au / au_std. Values are Candide-3
 * animation-unit coefficients: 0 = neutral, about 1 = full extent.
 * The three eye closures are measured on the frame's own lid landmarks instead:
 * 1 - (lid gap / eye width) / the user's own neutral of it (learned over the last
 * seconds of tracking), scaled so that 1 = shut, 0 = the user's neutral, below 0 =
 * wider than neutral, clamped to [-1, 1]; no filtering over frames, so they follow
 * the lids on the frame they move (docs/kernel.md, "Eye closure"). Drive an
 * avatar's blink with max(0, closure) and its eye-wide shape with max(0, -closure). */
#define FT_AU_UPPER_LIP_RAISER      0  /* Candide AUV0,  FACS AU10 */
#define FT_AU_JAW_DROP              1  /* Candide AUV11, FACS AU26/27 */
#define FT_AU_LIP_STRETCHER         2  /* Candide AUV2,  FACS AU20 */
#define FT_AU_BROW_LOWERER          3  /* Candide AUV3,  FACS AU4 */
#define FT_AU_LIP_CORNER_DEPRESSOR  4  /* Candide AUV14, FACS AU13/15 */
#define FT_AU_OUTER_BROW_RAISER     5  /* Candide AUV5,  FACS AU2 */
#define FT_AU_EYES_CLOSED           6  /* Candide AUV6,  FACS AU43/45: mean of the two eyes' closures */
#define FT_AU_LID_TIGHTENER         7  /* Candide AUV7,  FACS AU7 */
#define FT_AU_NOSE_WRINKLER         8  /* Candide AUV8,  FACS AU9 */
#define FT_AU_LIP_PRESSER           9  /* Candide AUV9,  FACS AU23/24 */
#define FT_AU_UPPER_LID_RAISER     10  /* Candide AUV10, FACS AU5 */
#define FT_AU_LEFT_EYE_CLOSED      11  /* subject's left eye's closure (iBUG 42-47 lids) */
#define FT_AU_RIGHT_EYE_CLOSED     12  /* subject's right eye's closure (iBUG 36-41 lids) */
#define FT_AU_COUNT                13

/* Lowercase name of an animation unit ("jaw_drop", ...); NULL when index is
 * out of range. Static text. Thread safety: any thread. */
FT_API const char *ft_au_name(int32_t index);

#define FT_LANDMARK_COUNT 68  /* iBUG 300-W 68-point markup */

typedef enum ft_tracking {
  FT_TRACKING_NONE = 0,      /* no face model output (no frame yet, or the stage is absent) */
  FT_TRACKING_SEARCHING = 1, /* looking for a face; pose/AU fields are zero */
  FT_TRACKING_TRACKING = 2   /* a face is tracked; every field below is filled */
} ft_tracking;

/* The tracker's output for the newest processed frame. Append-only.
 * While tracking != FT_TRACKING_TRACKING, the pose, AU, measure and landmark
 * fields are zero: the library never reports a value it did not measure. */
typedef struct ft_state {
  uint32_t struct_size;
  uint64_t frame_index;          /* frames processed so far, 1-based for the first frame */
  int64_t timestamp_us;          /* the frame's timestamp (arrival time if it had none) */
  int32_t tracking;              /* ft_tracking */
  float confidence;              /* 0..1: does the landmark shape sit on a face */
  float rotation_deg[3];         /* yaw, pitch, roll (see the conventions above) */
  float quaternion[4];           /* w, x, y, z */
  float translation_mm[3];       /* head origin in the camera frame */
  float rotation_std_deg[3];     /* one standard deviation of yaw, pitch, roll (from the EKF covariance) */
  float translation_std_mm[3];
  float au[FT_AU_COUNT];         /* animation units, see FT_AU_* */
  float au_std[FT_AU_COUNT];
  float eyelid_mm[2];            /* eyelid opening, subject's left, right eye, mm: the fitted face's neutral opening x (1 - closure), >= 0 */
  float mouth_width_mm, mouth_height_mm;  /* mouth corner to corner; inner lip opening */
  float landmarks[FT_LANDMARK_COUNT][2];  /* image pixels, 0-based, iBUG order */
  float face_box[4];             /* x, y, width, height of the face in pixels */
  int32_t shape_registered;      /* 1 once the person's shape and scale are fitted and frozen */
  /* appended in 0.1.0 */
  int32_t detected;              /* 1 if the face detector ran on this frame */
  int64_t latency_us;            /* capture timestamp (or arrival) to state published */
  int32_t camera_status;         /* ft_camera_status; FT_CAMERA_NONE when frames are pushed */
  /* appended in 0.2.0 */
  /* Eye closure events, per eye (subject's left, right). An eye is closed on a
   * frame while its closure, au[FT_AU_LEFT_EYE_CLOSED] / au[FT_AU_RIGHT_EYE_CLOSED],
   * is at least FT_EYE_CLOSED_AT (set above the narrowing of a squint or a lowered
   * gaze; no labelled clip of either was available to measure it, docs/kernel.md).
   * A closure is a run of closed frames; it is counted when the eye is seen
   * open again, and a tracking loss ends it uncounted. A blink shows as both
   * eyes' closures overlapping, a wink as one eye's alone. Kept across frames
   * without a face (closed_now is then 0); ft_reset zeroes them. */
  int32_t eye_closed_now[2];          /* 1 while that eye is closed on this frame */
  uint32_t blink_count[2];            /* closures completed since the tracker started */
  int64_t last_closure_start_us[2];   /* timestamp of the current or last closure's first frame; 0 = none yet */
  float last_closure_ms[2];           /* its length: so far while closed, else to the frame it opened */
  uint8_t landmark_visible[FT_LANDMARK_COUNT]; /* 1 = seen; 0 = hidden by the head turned away (or no
                                                  face): its landmarks[] entry is then a guess */
} ft_state;

/* The closure at or above which an eye counts as closed in ft_state's events
 * (and the head mouse's default eye_closed_on). */
#define FT_EYE_CLOSED_AT 0.6f

/* ------------------------------------------------------------- tracker */
typedef struct ft_tracker ft_tracker;

/* Creates a tracker. config may be NULL for all defaults. On success *out
 * receives the handle; on failure *out is untouched.
 * Thread safety: any thread. */
FT_API ft_status ft_create(const ft_config *config, ft_tracker **out);

/* Destroys a tracker (closes its camera and mouse output first). NULL is a no-op.
 * Thread safety: no other call on this handle may be running or follow. */
FT_API void ft_destroy(ft_tracker *tracker);

/* Message of the last failed call on this handle; "" when none. The text is
 * valid until the next call on the handle. Thread safety: same as the handle. */
FT_API const char *ft_tracker_error(const ft_tracker *tracker);

/* Processes one frame (or, with FT_THREADING_ASYNC, queues it: the newest wins).
 * Fails with FT_ERR_WRONG_STATE while a camera is open on the tracker.
 * Thread safety: one thread at a time per handle. */
FT_API ft_status ft_push_frame(ft_tracker *tracker, const ft_frame *frame);

/* Copies the newest published state. The caller sets state->struct_size; only
 * the fields it covers are written. Never blocks on frame processing and never
 * returns a torn state. Thread safety: any thread, any time (also concurrently
 * with ft_push_frame and the camera thread). */
FT_API ft_status ft_get_state(ft_tracker *tracker, ft_state *state);

/* Forgets the registered person shape: the next frames fit shape and scale
 * anew (shape_registered returns to 0). Thread safety: one thread per handle. */
FT_API ft_status ft_reset_registration(ft_tracker *tracker);

/* Forgets everything tracked (face, pose, shape): the next frame detects anew.
 * Thread safety: one thread per handle. */
FT_API ft_status ft_reset(ft_tracker *tracker);

/* Where a 68-point source puts the jaw (points 0-16), so the kernel weighs it
 * right (docs/kernel.md, "Jaw conventions"). */
typedef enum ft_jaw_convention {
  /* On the face's outline as seen, sliding over the cheek as the head turns:
   * 300-W / iBUG hand annotation, dlib, facetrack's own landmark stage. */
  FT_JAW_OUTLINE = 0,
  /* Fixed points of the 3D face, drawn where they project even where the cheek
   * hides them: a fitted 3D face's (AFLW2000-3D, 300W-LP, 3DDFA). */
  FT_JAW_SURFACE = 1
} ft_jaw_convention;

/* Bring your own landmarks: 68 points from another detector, run through the 3D
 * kernel without the image stage. A point with a NaN coordinate is missing. */
typedef struct ft_landmarks {
  uint32_t struct_size;
  int32_t count;                          /* must be FT_LANDMARK_COUNT */
  float points[FT_LANDMARK_COUNT][2];     /* image pixels, 0-based; NaN = missing */
  int32_t image_width, image_height;      /* the image the points belong to */
  int64_t timestamp_us;                   /* 0 = arrival time */
  /* appended in 0.2.0 (a caller's older, shorter struct gets FT_JAW_OUTLINE) */
  int32_t jaw_convention;                 /* ft_jaw_convention, default FT_JAW_OUTLINE */
} ft_landmarks;

/* Sets struct_size, count = 68, every point NaN, the rest zero. Thread safety: any thread. */
FT_API void ft_landmarks_init(ft_landmarks *landmarks);

/* Runs the kernel on given landmarks and publishes a state like ft_push_frame.
 * Thread safety: one thread at a time per handle. */
FT_API ft_status ft_push_landmarks(ft_tracker *tracker, const ft_landmarks *landmarks);

/* State callback: called on the processing thread after every published state.
 * It must return quickly and must not call ft_destroy on the same tracker. */
typedef void (*ft_state_callback)(const ft_state *state, void *user_data);

/* Installs (or with NULL removes) the state callback.
 * Thread safety: one thread per handle; takes effect from the next frame. */
FT_API ft_status ft_set_state_callback(ft_tracker *tracker, ft_state_callback callback,
                                       void *user_data);

/* Per-stage timing and counters, for benchmarks and latency displays. */
typedef struct ft_stats {
  uint32_t struct_size;
  uint64_t frames_processed;
  uint64_t frames_dropped;       /* frames replaced by a newer one before processing */
  uint64_t detections;           /* detector runs */
  double convert_ms, detect_ms, landmarks_ms, kernel_ms;  /* last frame, per stage */
  double total_ms;               /* last frame, whole pipeline */
  int64_t last_latency_us;       /* capture timestamp to state published, last frame */
  double mean_latency_us;        /* over all frames */
  /* appended with the senders (ft_sender_add): sums over every sender this
   * tracker has had, counted on the sender thread */
  uint64_t sender_frames_sent;     /* frames of which at least one datagram left */
  uint64_t sender_frames_skipped;  /* over a sender's rate limit, or nothing to send (no face) */
  uint64_t sender_frames_replaced; /* a newer frame arrived before the sender thread took this one */
  uint64_t sender_packets_sent;    /* UDP datagrams the OS accepted */
  uint64_t sender_send_errors;     /* datagrams the OS refused (receiver absent, no route, buffer full) */
  uint64_t sender_bytes_sent;
} ft_stats;

/* Copies the counters. Thread safety: any thread, any time. */
FT_API ft_status ft_get_stats(ft_tracker *tracker, ft_stats *stats);

/* --------------------------------------------------------------- camera */
typedef enum ft_camera_status {
  FT_CAMERA_NONE = 0,        /* no camera opened: frames are pushed by the caller */
  FT_CAMERA_STREAMING = 1,
  FT_CAMERA_RECONNECTING = 2 /* the device went away; retrying at reconnect_interval_ms */
} ft_camera_status;

typedef enum ft_camera_format {
  FT_CAMERA_FORMAT_ANY = 0,  /* prefer YUYV at the requested size, else MJPEG */
  FT_CAMERA_FORMAT_YUYV = 1,
  FT_CAMERA_FORMAT_MJPEG = 2
} ft_camera_format;

typedef struct ft_camera_config {
  uint32_t struct_size;
  const char *device;            /* "/dev/video0"; NULL = use index */
  int32_t index;                 /* /dev/video<index> when device is NULL; default 0 */
  int32_t width, height;         /* requested size; the nearest supported mode is used. Default 640x480 */
  int32_t fps;                   /* requested frame rate; default 30 */
  int32_t format;                /* ft_camera_format */
  int32_t exposure;              /* absolute exposure in driver units; -1 = leave as is */
  int32_t gain;                  /* -1 = leave as is */
  int32_t auto_exposure;         /* -1 = leave as is, 0 = manual, 1 = auto */
  int32_t reconnect_interval_ms; /* after an unplug; default 1000 */
  int32_t timeout_ms;            /* wait for a frame before FT_ERR_TIMEOUT; default 2000 */
} ft_camera_config;

/* What the camera actually delivers after negotiation. */
typedef struct ft_camera_info {
  uint32_t struct_size;
  int32_t width, height;
  float fps;
  int32_t format;                /* ft_camera_format actually used */
  int32_t status;                /* ft_camera_status */
  char card[64];                 /* driver's device name, NUL-terminated */
  /* appended in 0.1.0 */
  uint64_t frames_captured;      /* frames read from the device since ft_camera_open */
  uint32_t reconnects;           /* successful re-opens after an unplug */
  ft_status last_fault;          /* latest capture fault (FT_ERR_TIMEOUT, FT_ERR_DEVICE_GONE, ...), FT_OK if none */
  char fault_message[160];       /* its message, NUL-terminated; "" if none */
} ft_camera_info;

/* Sets struct_size and every default. Thread safety: any thread. */
FT_API void ft_camera_config_init(ft_camera_config *config);

/* Opens a V4L2 camera and starts the tracker's capture + processing thread.
 * Thread safety: one thread per handle. */
FT_API ft_status ft_camera_open(ft_tracker *tracker, const ft_camera_config *config);

/* Stops the thread and closes the camera. FT_ERR_WRONG_STATE when none is open.
 * Thread safety: one thread per handle; not from the state callback. */
FT_API ft_status ft_camera_close(ft_tracker *tracker);

/* Reports the negotiated mode and status. FT_ERR_WRONG_STATE when none is open.
 * Thread safety: any thread. */
FT_API ft_status ft_camera_get_info(ft_tracker *tracker, ft_camera_info *info);

/* ---------------------------------------------------------- head mouse */
typedef struct ft_mouse ft_mouse;

typedef enum ft_mouse_sink {
  FT_MOUSE_SINK_POLL = 0,    /* no OS output: read events from ft_mouse_update / the callback */
  FT_MOUSE_SINK_UINPUT = 1,  /* Linux /dev/uinput virtual pointer */
  FT_MOUSE_SINK_HID = 2      /* boot-protocol mouse reports written to a HID device (hidapi) */
} ft_mouse_sink;

typedef enum ft_mouse_mode {
  FT_MOUSE_RELATIVE = 0,     /* rotation away from neutral sets pointer speed */
  FT_MOUSE_ABSOLUTE = 1      /* rotation maps to a screen position */
} ft_mouse_mode;

typedef enum ft_mouse_action {
  FT_ACTION_NONE = 0,
  FT_ACTION_LEFT_CLICK = 1,
  FT_ACTION_RIGHT_CLICK = 2,
  FT_ACTION_DOUBLE_CLICK = 3,
  FT_ACTION_DRAG_TOGGLE = 4,   /* press left, hold until the gesture repeats */
  FT_ACTION_PAUSE_TOGGLE = 5,  /* stop / resume pointer motion, tracking continues */
  FT_ACTION_RECENTER = 6
} ft_mouse_action;

#define FT_MOUSE_BUTTON_LEFT   1
#define FT_MOUSE_BUTTON_RIGHT  2
#define FT_MOUSE_BUTTON_MIDDLE 4

typedef struct ft_mouse_config {
  uint32_t struct_size;
  int32_t sink;                  /* ft_mouse_sink */
  int32_t mode;                  /* ft_mouse_mode */
  /* HID sink: device by path, or by vendor/product id when path is NULL. */
  const char *hid_path;
  uint16_t hid_vendor_id, hid_product_id;
  /* Screen size for absolute mode and clamping, pixels. Default 1920x1080. */
  int32_t screen_width, screen_height;
  /* Relative mode gain curve: speed = max_speed * clamp((|angle| - dead_zone) / range, 0, 1)^exponent */
  float dead_zone_deg;           /* default 2 */
  float range_deg;               /* angle past the dead zone that gives max speed; default 15 */
  float exponent;                /* default 1.5 */
  float max_speed_px_s;          /* default 1200 */
  /* Absolute mode: angle span mapped to the whole screen width/height. Default 30 x 20 degrees. */
  float absolute_span_deg[2];
  float smoothing;               /* 0..1, one-pole smoothing of the pointer velocity; default 0.5 */
  float auto_recenter_s;         /* time constant of the slow drift toward the current pose; 0 = off (default) */
  float min_confidence;          /* below it the pointer freezes; default 0.5 */
  /* Gestures. */
  int32_t dwell_ms;              /* pointer still this long -> dwell action; default 1000 */
  float dwell_radius_px;         /* "still" means within this radius; default 15 */
  int32_t dwell_action;          /* ft_mouse_action; default FT_ACTION_NONE */
  int32_t long_blink_ms;         /* both eyes closed at least this long; default 700 (natural blinks: up to 467 ms on the ZJU clips) */
  int32_t long_blink_action;     /* default FT_ACTION_LEFT_CLICK */
  int32_t wink_ms;               /* one eye closed, the other open, at least this long; default 250 */
  int32_t wink_left_action;      /* default FT_ACTION_LEFT_CLICK */
  int32_t wink_right_action;     /* default FT_ACTION_RIGHT_CLICK */
  int32_t mouth_open_ms;         /* jaw drop held at least this long; default 400 */
  int32_t mouth_open_action;     /* default FT_ACTION_PAUSE_TOGGLE */
  /* Hysteresis on the per-eye closure AU; default FT_EYE_CLOSED_AT (0.6) / 0.45. A closed latch counts
   * only while that eye's eyelid_mm is at most 0.5 of its open-eye opening (docs/mouse.md). */
  float eye_closed_on, eye_closed_off;
  float mouth_open_on, mouth_open_off;  /* hysteresis on jaw-drop AU; default 0.5 / 0.3 */
} ft_mouse_config;

/* One update's output. */
typedef struct ft_mouse_event {
  uint32_t struct_size;
  int32_t dx, dy;                /* relative motion this update, pixels */
  int32_t x, y;                  /* pointer position (absolute mode, or integrated relative motion) */
  uint32_t buttons;              /* FT_MOUSE_BUTTON_* held down after this update */
  uint32_t clicks;               /* FT_MOUSE_BUTTON_* clicked (pressed and released) in this update */
  int32_t frozen;                /* 1 when tracking was lost or confidence low: no motion */
  int32_t paused;                /* 1 while the pause gesture holds the pointer */
  int32_t gesture;               /* ft_mouse_action fired in this update, FT_ACTION_NONE if none */
} ft_mouse_event;

typedef void (*ft_mouse_callback)(const ft_mouse_event *event, void *user_data);

/* Sets struct_size and every default. Thread safety: any thread. */
FT_API void ft_mouse_config_init(ft_mouse_config *config);

/* Creates a head mouse bound to a tracker (tracker may be NULL for a mouse
 * driven only by ft_mouse_update). With a camera open on the tracker, the mouse
 * is updated automatically after every frame. Opening the sink fails with
 * FT_ERR_NOT_FOUND / FT_ERR_PERMISSION / FT_ERR_DEVICE and a message saying
 * what is missing. Thread safety: one thread per tracker. */
FT_API ft_status ft_mouse_create(ft_tracker *tracker, const ft_mouse_config *config,
                                 ft_mouse **out);

/* Detaches from the tracker, releases buttons and closes the sink. NULL is a no-op. */
FT_API void ft_mouse_destroy(ft_mouse *mouse);

/* Takes the current head pose as the new neutral (centre of the screen). */
FT_API ft_status ft_mouse_recenter(ft_mouse *mouse);

/* Feeds one state (live or replayed), writes the resulting event to *out (may
 * be NULL) and to the sink. Thread safety: one thread per mouse. */
FT_API ft_status ft_mouse_update(ft_mouse *mouse, const ft_state *state, ft_mouse_event *out);

/* Installs (or with NULL removes) a callback called with every event. */
FT_API ft_status ft_mouse_set_callback(ft_mouse *mouse, ft_mouse_callback callback,
                                       void *user_data);

/* Message of the last failed call on this mouse, or of the last failed
 * automatic update on the camera thread (a sink that went away); "" when none.
 * Valid until the next call on the mouse. Thread safety: the app's thread. */
FT_API const char *ft_mouse_error(ft_mouse *mouse);

/* ----------------------------------------------------------- blendshapes */
/* The 52 ARKit blendshape coefficients (Apple's names and order; left/right
 * are the subject's own), each 0..1, relative to the user's neutral face: the
 * per-coefficient median over the first FT_BLENDSHAPE_NEUTRAL_FRAMES tracked
 * frames after the person's shape is registered (ft_state.shape_registered;
 * the user rests, looking at the camera, for those first seconds), or over the
 * tracked, registered frames after ft_capture_neutral(). ft_reset and ft_reset_registration forget the neutral.
 * The mapping of each coefficient: docs/output.md. Coefficients 68 landmarks
 * cannot observe (gaze, jawForward, dimples, shrugs, cheekPuff, cheekSquint,
 * tongueOut) are always 0: ft_blendshape_observed() says which. */
#define FT_BLENDSHAPE_COUNT 52
#define FT_BLENDSHAPE_NEUTRAL_FRAMES 30
#define FT_BS_EYE_BLINK_LEFT          0
#define FT_BS_EYE_LOOK_DOWN_LEFT      1
#define FT_BS_EYE_LOOK_IN_LEFT        2
#define FT_BS_EYE_LOOK_OUT_LEFT       3
#define FT_BS_EYE_LOOK_UP_LEFT        4
#define FT_BS_EYE_SQUINT_LEFT         5
#define FT_BS_EYE_WIDE_LEFT           6
#define FT_BS_EYE_BLINK_RIGHT         7
#define FT_BS_EYE_LOOK_DOWN_RIGHT     8
#define FT_BS_EYE_LOOK_IN_RIGHT       9
#define FT_BS_EYE_LOOK_OUT_RIGHT     10
#define FT_BS_EYE_LOOK_UP_RIGHT      11
#define FT_BS_EYE_SQUINT_RIGHT       12
#define FT_BS_EYE_WIDE_RIGHT         13
#define FT_BS_JAW_FORWARD            14
#define FT_BS_JAW_LEFT               15
#define FT_BS_JAW_RIGHT              16
#define FT_BS_JAW_OPEN               17
#define FT_BS_MOUTH_CLOSE            18
#define FT_BS_MOUTH_FUNNEL           19
#define FT_BS_MOUTH_PUCKER           20
#define FT_BS_MOUTH_LEFT             21
#define FT_BS_MOUTH_RIGHT            22
#define FT_BS_MOUTH_SMILE_LEFT       23
#define FT_BS_MOUTH_SMILE_RIGHT      24
#define FT_BS_MOUTH_FROWN_LEFT       25
#define FT_BS_MOUTH_FROWN_RIGHT      26
#define FT_BS_MOUTH_DIMPLE_LEFT      27
#define FT_BS_MOUTH_DIMPLE_RIGHT     28
#define FT_BS_MOUTH_STRETCH_LEFT     29
#define FT_BS_MOUTH_STRETCH_RIGHT    30
#define FT_BS_MOUTH_ROLL_LOWER       31
#define FT_BS_MOUTH_ROLL_UPPER       32
#define FT_BS_MOUTH_SHRUG_LOWER      33
#define FT_BS_MOUTH_SHRUG_UPPER      34
#define FT_BS_MOUTH_PRESS_LEFT       35
#define FT_BS_MOUTH_PRESS_RIGHT      36
#define FT_BS_MOUTH_LOWER_DOWN_LEFT  37
#define FT_BS_MOUTH_LOWER_DOWN_RIGHT 38
#define FT_BS_MOUTH_UPPER_UP_LEFT    39
#define FT_BS_MOUTH_UPPER_UP_RIGHT   40
#define FT_BS_BROW_DOWN_LEFT         41
#define FT_BS_BROW_DOWN_RIGHT        42
#define FT_BS_BROW_INNER_UP          43
#define FT_BS_BROW_OUTER_UP_LEFT     44
#define FT_BS_BROW_OUTER_UP_RIGHT    45
#define FT_BS_CHEEK_PUFF             46
#define FT_BS_CHEEK_SQUINT_LEFT      47
#define FT_BS_CHEEK_SQUINT_RIGHT     48
#define FT_BS_NOSE_SNEER_LEFT        49
#define FT_BS_NOSE_SNEER_RIGHT       50
#define FT_BS_TONGUE_OUT             51

typedef struct ft_blendshapes {
  uint32_t struct_size;
  uint64_t frame_index;          /* the state these belong to (ft_state.frame_index) */
  int32_t valid;                 /* 1: a tracked face and a captured neutral; 0: every value is 0 */
  int32_t neutral_ready;         /* 1 once the neutral face is captured */
  int32_t neutral_frames;        /* tracked frames in the neutral so far (FT_BLENDSHAPE_NEUTRAL_FRAMES when ready) */
  float values[FT_BLENDSHAPE_COUNT];  /* 0..1, see FT_BS_* */
} ft_blendshapes;

/* Apple's name of a coefficient ("eyeBlinkLeft", "jawOpen", ...); NULL out of
 * range. Static text. Thread safety: any thread. */
FT_API const char *ft_blendshape_name(int32_t index);

/* 1 if facetrack measures this coefficient, 0 if it is always 0, -1 out of
 * range. Thread safety: any thread. */
FT_API int32_t ft_blendshape_observed(int32_t index);

/* Copies the blendshapes of the newest published state (only the fields the
 * caller's struct_size covers). Thread safety: any thread, any time, like ft_get_state. */
FT_API ft_status ft_get_blendshapes(ft_tracker *tracker, ft_blendshapes *out);

/* The next FT_BLENDSHAPE_NEUTRAL_FRAMES tracked frames become the user's
 * neutral face (ask them to rest and look at the camera); blendshapes read 0
 * (valid = 0) meanwhile. Thread safety: one thread per handle. */
FT_API ft_status ft_capture_neutral(ft_tracker *tracker);

/* ---------------------------------------------------------------- senders */
/* Outputs that stream every published frame to another app over UDP, on a
 * thread of their own: the processing thread only copies the frame, it never
 * waits for a socket. URLs (HOST = name, IPv4, or [IPv6]; PORT optional):
 *   vmc://HOST:PORT        VMC protocol (OSC 1.0), default port 39539: head and
 *                          neck bones, the 52 ARKit and the VRM blendshapes
 *   opentrack://HOST:PORT  opentrack "UDP over network", default 4242
 *   osf://HOST:PORT        OpenSeeFace's packet (VSeeFace, VTube Studio), default 11573
 * Wire formats, units and coordinate conversions: docs/output.md. A receiver
 * that is absent or goes away costs nothing but counted send errors. */
typedef enum ft_sender_protocol {
  FT_SENDER_VMC = 1,
  FT_SENDER_OPENTRACK = 2,
  FT_SENDER_OSF = 3
} ft_sender_protocol;

typedef struct ft_sender_config {
  uint32_t struct_size;
  const char *url;               /* required; copied */
  float max_rate_hz;             /* at most this many frames per second, on the frames' capture
                                  * timestamps; 0 = every frame; up to 1000. Default 60 */
  int32_t vmc_arkit_names;       /* vmc: send the 52 ARKit names ("perfect sync"). Default 1 */
  int32_t vmc_vrm_names;         /* vmc: send Blink_L, Blink_R, A, I, U, E, O. Default 1 */
} ft_sender_config;

/* A sender's state and counters. */
typedef struct ft_sender_info {
  uint32_t struct_size;
  int32_t protocol;              /* ft_sender_protocol */
  char address[64];              /* resolved destination, "127.0.0.1:39539", NUL-terminated */
  uint64_t frames_sent, frames_skipped, packets_sent, send_errors, bytes_sent;  /* as in ft_stats */
  ft_status last_error;          /* latest send failure (FT_ERR_IO), FT_OK if none */
  char error_message[160];       /* its message, NUL-terminated; "" if none */
} ft_sender_info;

/* Sets struct_size and every default (url NULL). Thread safety: any thread. */
FT_API void ft_sender_config_init(ft_sender_config *config);

/* Checks a sender URL without any network access: FT_OK, or
 * FT_ERR_INVALID_ARGUMENT with ft_last_error() naming what is wrong.
 * Thread safety: any thread. */
FT_API ft_status ft_sender_check_url(const char *url);

/* Attaches a sender to the tracker; *out_id (may be NULL) receives its id.
 * FT_ERR_INVALID_ARGUMENT for a bad URL or rate, FT_ERR_NOT_FOUND for a host
 * that does not resolve, FT_ERR_IO for no socket or no route to the host.
 * Works with pushed frames and with an open camera.
 * Thread safety: one thread per handle (not from the state callback). */
FT_API ft_status ft_sender_add(ft_tracker *tracker, const ft_sender_config *config, int32_t *out_id);

/* Detaches and closes a sender; once it returns the sender sends no more.
 * FT_ERR_NOT_FOUND for an unknown id. Thread safety: one thread per handle. */
FT_API ft_status ft_sender_remove(ft_tracker *tracker, int32_t id);

/* Copies a sender's counters. FT_ERR_NOT_FOUND for an unknown id.
 * Thread safety: any thread. */
FT_API ft_status ft_sender_get_info(ft_tracker *tracker, int32_t id, ft_sender_info *info);

/* ---------------------------------------------------- struct sizes */
/* Ids of the public structs, for ft_struct_size. Values are frozen; a new
 * public struct gets the next id. */
typedef enum ft_struct_id {
  FT_STRUCT_FRAME = 0,         /* ft_frame */
  FT_STRUCT_CONFIG = 1,        /* ft_config */
  FT_STRUCT_STATE = 2,         /* ft_state */
  FT_STRUCT_LANDMARKS = 3,     /* ft_landmarks */
  FT_STRUCT_STATS = 4,         /* ft_stats */
  FT_STRUCT_CAMERA_CONFIG = 5, /* ft_camera_config */
  FT_STRUCT_CAMERA_INFO = 6,   /* ft_camera_info */
  FT_STRUCT_MOUSE_CONFIG = 7,  /* ft_mouse_config */
  FT_STRUCT_MOUSE_EVENT = 8,   /* ft_mouse_event */
  FT_STRUCT_BLENDSHAPES = 9,   /* ft_blendshapes */
  FT_STRUCT_SENDER_CONFIG = 10, /* ft_sender_config */
  FT_STRUCT_SENDER_INFO = 11,  /* ft_sender_info */
  FT_STRUCT_COUNT = 12
} ft_struct_id;

/* sizeof the public struct `which` (an ft_struct_id) as this library was built;
 * 0 for an unknown id. Bindings compare it with their own layouts at load time.
 * Thread safety: any thread, any time. */
FT_API size_t ft_struct_size(int32_t which);

#ifdef __cplusplus
}
#endif

#endif /* FACETRACK_H */
