"""facetrack: real-time 3D face tracking from one webcam (Python binding).

    import facetrack
    with facetrack.Tracker() as t:
        t.push(frame_bgr)              # numpy uint8 HxWx3
        s = t.state()
        if s.is_tracking:
            yaw, pitch, roll = s.rotation_deg
            print(s.aus["jaw_drop"])

facetrack.native is the 1:1 ctypes layer (the header's own names) and
facetrack.native_library() the loaded, checked library behind it.
"""
from . import _native as native
from ._loader import LibraryMismatch, load as native_library
from .errors import Error
from .mouse import Mouse, MouseEvent
from .tracker import (AU, Blendshapes, CameraInfo, CameraStatus, PixelFormat, SenderInfo, State, Stats, Tracker,
                      Tracking, au_names, blendshape_names)

__version__ = "%d.%d.%d" % (native.FT_VERSION_MAJOR, native.FT_VERSION_MINOR, native.FT_VERSION_PATCH)


def library_version():
    """Version string of the loaded libfacetrack."""
    v = native_library().ft_version()
    return "%d.%d.%d" % (v >> 16, (v >> 8) & 0xFF, v & 0xFF)


__all__ = ["AU", "Blendshapes", "SenderInfo", "blendshape_names", "CameraInfo", "CameraStatus", "Error", "LibraryMismatch", "Mouse", "MouseEvent",
           "PixelFormat", "State", "Stats", "Tracker", "Tracking", "au_names", "library_version",
           "native", "native_library"]
