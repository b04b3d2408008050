"""OwnedHandle: the lifetime and error plumbing shared by Tracker and Mouse.

Owns one opaque library handle: destroys it exactly once (close(), the context
manager, or garbage collection), refuses calls after that, and turns a failed
status into facetrack.Error with the handle's own message.
Thread safety: close() must not race other calls on the same object.
"""
import traceback

from . import _native as n
from .errors import Error, check


class OwnedHandle:
    _destroy = ""   # name of the ft_*_destroy function
    _error = ""     # name of the ft_*_error function
    _what = ""      # "tracker", "mouse": for messages

    _lib = None
    _handle = None
    _callback = None  # keeps an installed ctypes callback alive

    def close(self):
        """Destroys the handle. Idempotent."""
        if self._handle:
            getattr(self._lib, self._destroy)(self._handle)
            self._handle = None
            self._callback = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()

    def _h(self):
        if not self._handle:
            raise Error(n.FT_ERR_NULL_POINTER, f"the {self._what} is closed")
        return self._handle

    def _check(self, status):
        handle, error = self._handle, getattr(self._lib, self._error)
        return check(self._lib, status, (lambda: error(handle)) if handle else None)

    def _install_callback(self, setter, c_type, fn, convert):
        """Installs fn(convert(pointer.contents)) through setter(handle, callback, user)
        (None removes it). Exceptions in fn are printed: they must not unwind into C."""
        h = self._h()
        if fn is None:
            self._check(setter(h, c_type(), None))
            self._callback = None
            return

        def trampoline(pointer, _user):
            try:
                fn(convert(pointer.contents))
            except Exception:  # noqa: BLE001
                traceback.print_exc()

        cb = c_type(trampoline)
        self._check(setter(h, cb, None))
        self._callback = cb
