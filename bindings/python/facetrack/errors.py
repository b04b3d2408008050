"""facetrack.Error: a failed ft_* call, carrying its status code and message."""
from . import _native as n

_STATUS_NAMES = {getattr(n, k): k for k in dir(n) if k.startswith("FT_ERR_")}


class Error(RuntimeError):
    """A failed call. `status` is the ft_status (negative), `message` the library's text."""

    def __init__(self, status, message):
        self.status = int(status)
        self.message = message
        super().__init__(f"{self.status_name}: {message}")

    @property
    def status_name(self):
        return _STATUS_NAMES.get(self.status, f"status {self.status}")


def check(lib, status, handle_error=None):
    """Raises Error for a negative status, with the message handle_error() returns
    (the handle's ft_*_error text) or, without a handle, this thread's ft_last_error."""
    if status >= 0:
        return status
    raw = handle_error() if handle_error else lib.ft_last_error()
    message = raw.decode("utf-8", "replace") if raw else ""
    if not message:
        text = lib.ft_status_string(status)
        message = text.decode() if text else ""
    raise Error(status, message)
