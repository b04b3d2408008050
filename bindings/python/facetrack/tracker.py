"""The friendly layer: Tracker, State and friends on top of the 1:1 ctypes layer.

Tracker owns one ft_tracker handle. Use it as a context manager (or call
close()); frames go in with push() as numpy arrays, results come out of state()
as a State dataclass of numpy arrays.

Thread safety (the C ABI's, rule 6): push/push_landmarks/reset/camera calls from
one thread at a time; state() and stats() from any thread at any time. A state
callback runs on the processing thread and must return quickly.
"""
import ctypes
import dataclasses
import enum
from typing import Callable, Dict, Optional

import numpy as np

from . import _native as n
from ._loader import load
from ._handle import OwnedHandle
from .errors import check


class PixelFormat(enum.IntEnum):
    GRAY8 = n.FT_PIXEL_GRAY8
    RGB24 = n.FT_PIXEL_RGB24
    BGR24 = n.FT_PIXEL_BGR24
    RGBA32 = n.FT_PIXEL_RGBA32
    BGRA32 = n.FT_PIXEL_BGRA32
    YUYV = n.FT_PIXEL_YUYV
    NV12 = n.FT_PIXEL_NV12
    I420 = n.FT_PIXEL_I420


class Tracking(enum.IntEnum):
    NONE = n.FT_TRACKING_NONE
    SEARCHING = n.FT_TRACKING_SEARCHING
    TRACKING = n.FT_TRACKING_TRACKING


class CameraStatus(enum.IntEnum):
    NONE = n.FT_CAMERA_NONE
    STREAMING = n.FT_CAMERA_STREAMING
    RECONNECTING = n.FT_CAMERA_RECONNECTING


class AU(enum.IntEnum):
    """Indices into State.au / State.au_std (FT_AU_* in the header)."""
    UPPER_LIP_RAISER = n.FT_AU_UPPER_LIP_RAISER
    JAW_DROP = n.FT_AU_JAW_DROP
    LIP_STRETCHER = n.FT_AU_LIP_STRETCHER
    BROW_LOWERER = n.FT_AU_BROW_LOWERER
    LIP_CORNER_DEPRESSOR = n.FT_AU_LIP_CORNER_DEPRESSOR
    OUTER_BROW_RAISER = n.FT_AU_OUTER_BROW_RAISER
    EYES_CLOSED = n.FT_AU_EYES_CLOSED
    LID_TIGHTENER = n.FT_AU_LID_TIGHTENER
    NOSE_WRINKLER = n.FT_AU_NOSE_WRINKLER
    LIP_PRESSER = n.FT_AU_LIP_PRESSER
    UPPER_LID_RAISER = n.FT_AU_UPPER_LID_RAISER
    LEFT_EYE_CLOSED = n.FT_AU_LEFT_EYE_CLOSED
    RIGHT_EYE_CLOSED = n.FT_AU_RIGHT_EYE_CLOSED


def au_names():
    """The library's AU names in index order ("upper_lip_raiser", "jaw_drop", ...)."""
    lib = load()
    return [lib.ft_au_name(i).decode() for i in range(n.FT_AU_COUNT)]


def blendshape_names():
    """The 52 ARKit names in index order ("eyeBlinkLeft", ..., "tongueOut")."""
    lib = load()
    return [lib.ft_blendshape_name(i).decode() for i in range(n.FT_BLENDSHAPE_COUNT)]


@dataclasses.dataclass(frozen=True)
class Blendshapes:
    """The 52 ARKit coefficients of one state (ft_blendshapes), relative to the
    user's neutral face; all 0 while valid is False."""
    frame_index: int
    valid: bool
    neutral_ready: bool
    neutral_frames: int
    values: dict  # name -> 0..1, in the library's order


@dataclasses.dataclass(frozen=True)
class SenderInfo:
    """One sender's destination and counters (ft_sender_info)."""
    protocol: int
    address: str
    frames_sent: int
    frames_skipped: int
    packets_sent: int
    send_errors: int
    bytes_sent: int
    last_error: int
    error_message: str


def _array(c_array, shape=None):
    a = np.ctypeslib.as_array(c_array).astype(np.float32, copy=True)
    return a if shape is None else a.reshape(shape)


@dataclasses.dataclass(frozen=True)
class State:
    """One published tracker state (ft_state). Arrays are copies, safe to keep."""
    frame_index: int
    timestamp_us: int
    tracking: Tracking
    confidence: float
    rotation_deg: np.ndarray        # yaw, pitch, roll
    quaternion: np.ndarray          # w, x, y, z
    translation_mm: np.ndarray
    rotation_std_deg: np.ndarray
    translation_std_mm: np.ndarray
    au: np.ndarray                  # (FT_AU_COUNT,), index with facetrack.AU
    au_std: np.ndarray
    aus: Dict[str, float]           # the same AUs by name: {"jaw_drop": 0.4, ...}
    eyelid_mm: np.ndarray           # subject's left, right
    mouth_width_mm: float
    mouth_height_mm: float
    landmarks: np.ndarray           # (68, 2) image pixels
    face_box: np.ndarray            # x, y, width, height
    shape_registered: bool
    detected: bool
    latency_us: int
    camera_status: CameraStatus
    # Eye closure events, subject's left, right (appended in 0.2.0)
    eye_closed_now: np.ndarray      # (2,) bool: closure >= EYE_CLOSED_AT on this frame
    blink_count: np.ndarray         # (2,) closures completed
    last_closure_start_us: np.ndarray  # (2,) first frame of the current or last closure, 0 = none
    last_closure_ms: np.ndarray     # (2,) its length (so far, while closed)
    landmark_visible: np.ndarray    # (68,) bool: False = hidden by the head turned away (or no face)

    @property
    def is_tracking(self):
        return self.tracking == Tracking.TRACKING

    @classmethod
    def from_c(cls, s, names):
        au = _array(s.au)
        return cls(frame_index=int(s.frame_index), timestamp_us=int(s.timestamp_us),
                   tracking=Tracking(s.tracking), confidence=float(s.confidence),
                   rotation_deg=_array(s.rotation_deg), quaternion=_array(s.quaternion),
                   translation_mm=_array(s.translation_mm), rotation_std_deg=_array(s.rotation_std_deg),
                   translation_std_mm=_array(s.translation_std_mm), au=au, au_std=_array(s.au_std),
                   aus={name: float(v) for name, v in zip(names, au)}, eyelid_mm=_array(s.eyelid_mm),
                   mouth_width_mm=float(s.mouth_width_mm), mouth_height_mm=float(s.mouth_height_mm),
                   landmarks=_array(s.landmarks, (n.FT_LANDMARK_COUNT, 2)), face_box=_array(s.face_box),
                   shape_registered=bool(s.shape_registered), detected=bool(s.detected),
                   latency_us=int(s.latency_us), camera_status=CameraStatus(s.camera_status),
                   eye_closed_now=np.array([bool(v) for v in s.eye_closed_now]),
                   blink_count=np.array(list(s.blink_count), dtype=np.uint32),
                   last_closure_start_us=np.array(list(s.last_closure_start_us), dtype=np.int64),
                   last_closure_ms=_array(s.last_closure_ms),
                   landmark_visible=np.array(list(s.landmark_visible), dtype=bool))


def _plain_fields(c_struct):
    return {name: getattr(c_struct, name) for name, _ in c_struct._fields_ if name != "struct_size"}


@dataclasses.dataclass(frozen=True)
class Stats:
    """Per-stage timings and counters (ft_stats)."""
    frames_processed: int
    frames_dropped: int
    detections: int
    convert_ms: float
    detect_ms: float
    landmarks_ms: float
    kernel_ms: float
    total_ms: float
    last_latency_us: int
    mean_latency_us: float
    sender_frames_sent: int = 0
    sender_frames_skipped: int = 0
    sender_frames_replaced: int = 0
    sender_packets_sent: int = 0
    sender_send_errors: int = 0
    sender_bytes_sent: int = 0


@dataclasses.dataclass(frozen=True)
class CameraInfo:
    """The negotiated camera mode (ft_camera_info)."""
    width: int
    height: int
    fps: float
    format: int
    status: CameraStatus
    card: str
    frames_captured: int
    reconnects: int
    last_fault: int          # ft_status of the latest capture fault, 0 if none
    fault_message: str


_FORMAT_NAMES = {"gray": PixelFormat.GRAY8, "gray8": PixelFormat.GRAY8, "rgb": PixelFormat.RGB24,
                 "rgb24": PixelFormat.RGB24, "bgr": PixelFormat.BGR24, "bgr24": PixelFormat.BGR24,
                 "rgba": PixelFormat.RGBA32, "rgba32": PixelFormat.RGBA32, "bgra": PixelFormat.BGRA32,
                 "bgra32": PixelFormat.BGRA32, "yuyv": PixelFormat.YUYV, "nv12": PixelFormat.NV12,
                 "i420": PixelFormat.I420}
# Bytes per pixel of the first plane, and the array layout each format arrives in.
_BYTES_PER_PIXEL = {PixelFormat.GRAY8: 1, PixelFormat.RGB24: 3, PixelFormat.BGR24: 3,
                    PixelFormat.RGBA32: 4, PixelFormat.BGRA32: 4, PixelFormat.YUYV: 2,
                    PixelFormat.NV12: 1, PixelFormat.I420: 1}
# Format assumed from the array's channel count when format= is not given.
_DEFAULT_FORMAT = {1: PixelFormat.GRAY8, 2: PixelFormat.YUYV, 3: PixelFormat.BGR24, 4: PixelFormat.BGRA32}


def _pixel_format(frame, fmt):
    if fmt is None:
        channels = 1 if frame.ndim == 2 else frame.shape[2]
        if channels not in _DEFAULT_FORMAT:
            raise ValueError(f"frame of shape {frame.shape}: expected HxW, HxWx3 or HxWx4")
        return _DEFAULT_FORMAT[channels]
    if isinstance(fmt, str):
        return _word("format", fmt, _FORMAT_NAMES)
    return PixelFormat(fmt)


def _image_geometry(frame, fmt):
    """(width, height) in pixels of `frame` laid out as `fmt`; ValueError if it cannot be."""
    bpp = _BYTES_PER_PIXEL[fmt]
    rows = frame.shape[0]
    row_bytes = frame.shape[1] * (frame.shape[2] if frame.ndim == 3 else 1)
    if row_bytes % bpp:
        raise ValueError(f"frame of shape {frame.shape} does not hold whole {fmt.name} pixels")
    width = row_bytes // bpp
    if fmt in (PixelFormat.NV12, PixelFormat.I420):
        if frame.ndim != 2 or rows % 3:
            raise ValueError(f"{fmt.name} frames are (height * 3 / 2) x width arrays, got {frame.shape}")
        return width, rows * 2 // 3
    return width, rows


def _rows_are_contiguous(frame):
    """True when every row is packed bytes (only the row stride may be larger)."""
    if frame.ndim == 3 and frame.strides[2] != 1:
        return False
    pixel = frame.shape[2] if frame.ndim == 3 else 1
    return frame.strides[1] == pixel and frame.strides[0] >= frame.shape[1] * pixel


def _covers_rows(frame):
    """The C ABI reads stride * rows bytes: true when that stays inside the array's buffer."""
    root = frame
    while isinstance(root.base, np.ndarray):
        root = root.base
    if not root.flags.c_contiguous:
        return False
    end = root.ctypes.data + root.nbytes
    return frame.ctypes.data + frame.strides[0] * frame.shape[0] <= end


def _as_pushable(frame, fmt):
    """The array itself when the library can read it in place, else a packed copy."""
    planar = fmt in (PixelFormat.NV12, PixelFormat.I420)
    if frame.flags.c_contiguous:
        return frame
    if not planar and _rows_are_contiguous(frame) and _covers_rows(frame):
        return frame
    return np.ascontiguousarray(frame)


class Tracker(OwnedHandle):
    """One face tracker (ft_tracker). Config fields are keyword arguments named as in
    ft_config (landmark_model_path, focal_length_px, interpupillary_mm, threading, ...);
    threading and motion_model also accept "sync"/"async" and "zero_order"/"constant_velocity".
    """
    _destroy, _error, _what = "ft_destroy", "ft_tracker_error", "tracker"

    def __init__(self, **config):
        self._lib = load()
        self._names = au_names()
        c = n.ft_config()
        self._lib.ft_config_init(ctypes.byref(c))
        _apply_config(c, config)
        handle = ctypes.POINTER(n.ft_tracker)()
        check(self._lib, self._lib.ft_create(ctypes.byref(c), ctypes.byref(handle)))
        self._handle = handle

    # ---------------------------------------------------------------- frames
    def push(self, frame, format=None, timestamp_us=0):
        """Processes one image: a uint8 numpy array HxW (gray), HxWx3 (BGR unless
        format="rgb"), HxWx4 (BGRA unless format="rgba"), HxWx2 or Hx(2W) for YUYV,
        or (3H/2)xW for NV12/I420. Any strides: the array is read in place when its
        rows are packed, copied otherwise. Returns None; read the result with state().
        """
        h = self._h()
        frame = np.asarray(frame)
        if frame.dtype != np.uint8:
            raise TypeError(f"frame dtype is {frame.dtype}: expected uint8")
        if frame.ndim not in (2, 3):
            raise ValueError(f"frame of shape {frame.shape}: expected HxW, HxWx3 or HxWx4")
        fmt = _pixel_format(frame, format)
        frame = _as_pushable(frame, fmt)
        width, height = _image_geometry(frame, fmt)
        f = n.ft_frame()
        self._lib.ft_frame_init(ctypes.byref(f))
        f.data = frame.ctypes.data
        f.width, f.height, f.stride = width, height, frame.strides[0]
        f.format, f.timestamp_us = int(fmt), int(timestamp_us)
        self._check(self._lib.ft_push_frame(h, ctypes.byref(f)))

    def push_landmarks(self, points, image_size, timestamp_us=0, jaw="outline"):
        """Runs the 3D kernel on 68 (x, y) points from another detector; NaN = missing.
        image_size = (width, height) of the image the points belong to. jaw: where the
        source puts the jaw (points 0-16), "outline" (the visible outline: 300-W, dlib) or
        "surface" (a fitted 3D face's points: AFLW2000-3D, 300W-LP); facetrack.h's
        ft_jaw_convention."""
        h = self._h()
        pts = np.asarray(points, dtype=np.float32)
        if pts.shape != (n.FT_LANDMARK_COUNT, 2):
            raise ValueError(f"points of shape {pts.shape}: expected ({n.FT_LANDMARK_COUNT}, 2)")
        lm = n.ft_landmarks()
        self._lib.ft_landmarks_init(ctypes.byref(lm))
        np.ctypeslib.as_array(lm.points)[:] = pts
        lm.image_width, lm.image_height = int(image_size[0]), int(image_size[1])
        lm.timestamp_us = int(timestamp_us)
        lm.jaw_convention = _word("jaw", jaw, _JAW_WORDS)
        self._check(self._lib.ft_push_landmarks(h, ctypes.byref(lm)))

    # --------------------------------------------------------------- results
    def state(self):
        """The newest published State. Any thread, any time."""
        s = n.ft_state()
        s.struct_size = ctypes.sizeof(n.ft_state)
        self._check(self._lib.ft_get_state(self._h(), ctypes.byref(s)))
        return State.from_c(s, self._names)

    def stats(self):
        s = n.ft_stats()
        s.struct_size = ctypes.sizeof(n.ft_stats)
        self._check(self._lib.ft_get_stats(self._h(), ctypes.byref(s)))
        return Stats(**_plain_fields(s))

    def blendshapes(self):
        """The newest state's Blendshapes. Any thread, any time."""
        b = n.ft_blendshapes()
        b.struct_size = ctypes.sizeof(n.ft_blendshapes)
        self._check(self._lib.ft_get_blendshapes(self._h(), ctypes.byref(b)))
        names = blendshape_names()
        return Blendshapes(frame_index=int(b.frame_index), valid=bool(b.valid), neutral_ready=bool(b.neutral_ready),
                           neutral_frames=int(b.neutral_frames),
                           values={names[i]: float(b.values[i]) for i in range(n.FT_BLENDSHAPE_COUNT)})

    def capture_neutral(self):
        """The next tracked frames become the user's neutral face."""
        self._check(self._lib.ft_capture_neutral(self._h()))

    def add_sender(self, url, max_rate_hz=60.0, arkit_names=True, vrm_names=True):
        """Streams every frame to url (vmc://, opentrack://, osf://HOST[:PORT]); returns the sender id."""
        c = n.ft_sender_config()
        self._lib.ft_sender_config_init(ctypes.byref(c))
        encoded = url.encode()
        c.url = encoded
        c.max_rate_hz = max_rate_hz
        c.vmc_arkit_names = 1 if arkit_names else 0
        c.vmc_vrm_names = 1 if vrm_names else 0
        sender_id = ctypes.c_int32(0)
        self._check(self._lib.ft_sender_add(self._h(), ctypes.byref(c), ctypes.byref(sender_id)))
        return sender_id.value

    def remove_sender(self, sender_id):
        self._check(self._lib.ft_sender_remove(self._h(), sender_id))

    def sender_info(self, sender_id):
        i = n.ft_sender_info()
        i.struct_size = ctypes.sizeof(n.ft_sender_info)
        self._check(self._lib.ft_sender_get_info(self._h(), sender_id, ctypes.byref(i)))
        return SenderInfo(protocol=int(i.protocol), address=i.address.decode(), frames_sent=int(i.frames_sent),
                          frames_skipped=int(i.frames_skipped), packets_sent=int(i.packets_sent),
                          send_errors=int(i.send_errors), bytes_sent=int(i.bytes_sent),
                          last_error=int(i.last_error), error_message=i.error_message.decode("utf-8", "replace"))

    def set_state_callback(self, fn: Optional[Callable[[State], None]]):
        """Calls fn(State) on the processing thread after every published state
        (None removes it). Exceptions in fn are printed, never propagated into C."""
        names = self._names
        self._install_callback(self._lib.ft_set_state_callback, n.ft_state_callback, fn,
                               lambda c_state: State.from_c(c_state, names))

    def reset(self):
        """Forgets the face: the next frame detects anew."""
        self._check(self._lib.ft_reset(self._h()))

    def reset_registration(self):
        """Forgets the registered person shape and scale."""
        self._check(self._lib.ft_reset_registration(self._h()))

    # ---------------------------------------------------------------- camera
    def open_camera(self, device=None, **config):
        """Opens a V4L2 camera (device path or index=N) and starts tracking from it.
        Other keywords are ft_camera_config fields (width, height, fps, format, ...)."""
        h = self._h()
        c = n.ft_camera_config()
        self._lib.ft_camera_config_init(ctypes.byref(c))
        if device is not None:
            config["device"] = device
        if isinstance(config.get("format"), str):
            config["format"] = {"any": n.FT_CAMERA_FORMAT_ANY, "yuyv": n.FT_CAMERA_FORMAT_YUYV,
                                "mjpeg": n.FT_CAMERA_FORMAT_MJPEG}[config["format"].lower()]
        _apply_fields(c, config, "camera config")
        self._check(self._lib.ft_camera_open(h, ctypes.byref(c)))
        return self.camera_info()

    def close_camera(self):
        self._check(self._lib.ft_camera_close(self._h()))

    def camera_info(self):
        info = n.ft_camera_info()
        info.struct_size = ctypes.sizeof(n.ft_camera_info)
        self._check(self._lib.ft_camera_get_info(self._h(), ctypes.byref(info)))
        return CameraInfo(width=info.width, height=info.height, fps=float(info.fps), format=info.format,
                          status=CameraStatus(info.status), card=info.card.decode("utf-8", "replace"),
                          frames_captured=int(info.frames_captured), reconnects=int(info.reconnects),
                          last_fault=int(info.last_fault),
                          fault_message=info.fault_message.decode("utf-8", "replace"))

    @property
    def handle(self):
        """The raw POINTER(ft_tracker), for the 1:1 layer."""
        return self._h()


_CONFIG_WORDS = {"threading": {"sync": n.FT_THREADING_SYNC, "async": n.FT_THREADING_ASYNC},
                 "motion_model": {"zero_order": n.FT_MOTION_ZERO_ORDER,
                                  "constant_velocity": n.FT_MOTION_CONSTANT_VELOCITY}}


_JAW_WORDS = {"outline": n.FT_JAW_OUTLINE, "surface": n.FT_JAW_SURFACE}


def _word(key, value, words):
    """A named constant: one of words' keys, or the number itself."""
    if isinstance(value, str):
        try:
            return words[value.lower()]
        except KeyError:
            raise ValueError(f"{key}={value!r}: expected one of {sorted(words)}") from None
    return int(value)


def _apply_config(c, config):
    for key, words in _CONFIG_WORDS.items():
        if isinstance(config.get(key), str):
            config[key] = _word(key, config[key], words)
    _apply_fields(c, config, "config")


def _apply_fields(c, values, what):
    """Sets ctypes struct fields from keywords; strings become UTF-8 char*."""
    known = {name for name, _ in c._fields_} - {"struct_size"}
    for key, value in values.items():
        if key not in known:
            raise TypeError(f"unknown {what} field {key!r}; known: {', '.join(sorted(known))}")
        if isinstance(value, str):
            value = value.encode()
        setattr(c, key, value)
