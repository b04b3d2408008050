"""The head mouse (ft_mouse): head pose -> pointer motion, face gestures -> clicks.

Mouse(tracker=None, sink="poll", mode="relative", **fields) where fields are
ft_mouse_config names (dead_zone_deg, max_speed_px_s, long_blink_action, ...).
With sink="poll" nothing reaches the OS: call update(state) and read the
MouseEvent. Thread safety: one thread per mouse (the C ABI's).
"""
import ctypes
import dataclasses
from typing import Callable, Optional

import numpy as np

from . import _native as n
from ._loader import load
from ._handle import OwnedHandle
from .errors import check
from .tracker import _apply_fields

_SINKS = {"poll": n.FT_MOUSE_SINK_POLL, "uinput": n.FT_MOUSE_SINK_UINPUT, "hid": n.FT_MOUSE_SINK_HID}
_MODES = {"relative": n.FT_MOUSE_RELATIVE, "absolute": n.FT_MOUSE_ABSOLUTE}


@dataclasses.dataclass(frozen=True)
class MouseEvent:
    """One update's output (ft_mouse_event)."""
    dx: int
    dy: int
    x: int
    y: int
    buttons: int
    clicks: int
    frozen: bool
    paused: bool
    gesture: int

    @classmethod
    def from_c(cls, e):
        return cls(dx=e.dx, dy=e.dy, x=e.x, y=e.y, buttons=e.buttons, clicks=e.clicks,
                   frozen=bool(e.frozen), paused=bool(e.paused), gesture=e.gesture)


def _word(table, value, what):
    if not isinstance(value, str):
        return int(value)
    try:
        return table[value.lower()]
    except KeyError:
        raise ValueError(f"{what}={value!r}: expected one of {sorted(table)}") from None


class Mouse(OwnedHandle):
    _destroy, _error, _what = "ft_mouse_destroy", "ft_mouse_error", "mouse"

    def __init__(self, tracker=None, sink="poll", mode="relative", **fields):
        self._lib = load()
        self._tracker = tracker  # the mouse is bound to it: keep it alive
        c = n.ft_mouse_config()
        self._lib.ft_mouse_config_init(ctypes.byref(c))
        c.sink, c.mode = _word(_SINKS, sink, "sink"), _word(_MODES, mode, "mode")
        _apply_fields(c, fields, "mouse config")
        handle = ctypes.POINTER(n.ft_mouse)()
        tracker_handle = tracker.handle if tracker is not None else None
        check(self._lib, self._lib.ft_mouse_create(tracker_handle, ctypes.byref(c), ctypes.byref(handle)))
        self._handle = handle

    def update(self, state):
        """Feeds one state (a facetrack.State, live or replayed, or a raw ft_state),
        drives the sink and returns the resulting MouseEvent."""
        raw = state if isinstance(state, n.ft_state) else _to_c_state(state)
        event = n.ft_mouse_event()
        event.struct_size = ctypes.sizeof(n.ft_mouse_event)
        self._check(self._lib.ft_mouse_update(self._h(), ctypes.byref(raw), ctypes.byref(event)))
        return MouseEvent.from_c(event)

    def recenter(self):
        """Takes the current head pose as the new neutral."""
        self._check(self._lib.ft_mouse_recenter(self._h()))

    def set_callback(self, fn: Optional[Callable[[MouseEvent], None]]):
        """Calls fn(MouseEvent) with every event (None removes it)."""
        self._install_callback(self._lib.ft_mouse_set_callback, n.ft_mouse_callback, fn, MouseEvent.from_c)


def _to_c_state(state):
    """A facetrack.State back into an ft_state (for replayed or synthetic states)."""
    s = n.ft_state()
    s.struct_size = ctypes.sizeof(n.ft_state)
    for name, _ in n.ft_state._fields_:
        if name == "struct_size":
            continue
        value = getattr(state, name)
        field = getattr(s, name)
        if isinstance(field, ctypes.Array):
            np.ctypeslib.as_array(field)[...] = np.asarray(value, dtype=np.float32).reshape(
                np.ctypeslib.as_array(field).shape)
        else:
            setattr(s, name, int(value) if isinstance(value, (bool, int)) else value)
    return s
