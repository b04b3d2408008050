"""Finds libfacetrack, refuses one that does not match this binding, binds functions.

Lookup order: $FACETRACK_LIBRARY (a path), a libfacetrack next to this package
(a wheel or a copy may ship it there), then the system's loader (ldconfig paths,
LD_LIBRARY_PATH). The first library that loads is checked; a mismatch is an
error, not a reason to try the next one, so the user sees what was found.

Thread safety: load() is idempotent and guarded by a lock; the returned object
is immutable after loading.
"""
import ctypes
import ctypes.util
import os
import sys
import threading

from . import _native as n

_LIB_NAMES = {"linux": ["libfacetrack.so.0", "libfacetrack.so"],
              "darwin": ["libfacetrack.0.dylib", "libfacetrack.dylib"],
              "win32": ["facetrack.dll"]}


class LibraryMismatch(ImportError):
    """The loaded libfacetrack is not the one this binding was written for."""


def _candidates():
    env = os.environ.get("FACETRACK_LIBRARY")
    if env:
        return [env], True
    names = _LIB_NAMES.get(sys.platform, _LIB_NAMES["linux"])
    here = os.path.dirname(os.path.abspath(__file__))
    beside = [os.path.join(here, name) for name in names if os.path.exists(os.path.join(here, name))]
    system = list(names)
    found = ctypes.util.find_library("facetrack")
    if found:
        system.append(found)
    return beside + system, False


def _open():
    paths, from_env = _candidates()
    errors = []
    for path in paths:
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            errors.append(f"{path}: {e}")
            if from_env:
                break
    hint = ("FACETRACK_LIBRARY is set but does not load" if from_env else
            "set FACETRACK_LIBRARY to the path of libfacetrack, or install the library")
    raise ImportError("facetrack: cannot load libfacetrack (" + hint + "):\n  " + "\n  ".join(errors))


class _Missing:
    """Stands in for a function the loaded library does not export."""

    def __init__(self, name, path):
        self.name, self.path = name, path

    def __call__(self, *args):
        from .errors import Error
        raise Error(n.FT_ERR_UNSUPPORTED,
                    f"{self.name} is not exported by {self.path}: this build of libfacetrack lacks it")


class Library:
    """The loaded C library: one attribute per ft_* function, with argtypes/restype set."""

    def __init__(self, cdll, path):
        self.path = path
        self.exported = set()
        for name, (restype, argtypes) in n.PROTOTYPES.items():
            try:
                fn = getattr(cdll, name)
            except AttributeError:
                if name in n.REQUIRED:
                    raise LibraryMismatch(f"facetrack: {path} does not export {name}: it is older "
                                          "than this binding; rebuild or update libfacetrack")
                setattr(self, name, _Missing(name, path))
                continue
            fn.restype, fn.argtypes = restype, argtypes
            setattr(self, name, fn)
            self.exported.add(name)


def check_compatible(lib, struct_ids=None):
    """Raises LibraryMismatch unless version and every struct size agree with this binding."""
    struct_ids = n.STRUCT_IDS if struct_ids is None else struct_ids
    version = lib.ft_version()
    major, minor = version >> 16, (version >> 8) & 0xFF
    if major != n.FT_VERSION_MAJOR or minor < n.FT_VERSION_MINOR or (major == 0 and minor != n.FT_VERSION_MINOR):
        raise LibraryMismatch(
            f"facetrack: {lib.path} is version {major}.{minor}.{version & 0xFF}, this binding needs "
            f"{n.FT_VERSION_MAJOR}.{n.FT_VERSION_MINOR}.x")
    wrong = []
    for which, struct in struct_ids.items():
        theirs, ours = lib.ft_struct_size(which), ctypes.sizeof(struct)
        if theirs != ours:
            wrong.append(f"{struct.__name__}: library {theirs} bytes, binding {ours} bytes")
    if wrong:
        raise LibraryMismatch(f"facetrack: {lib.path} has struct layouts this binding does not "
                              "match (binding and header out of sync):\n  " + "\n  ".join(wrong))


_lock = threading.Lock()
_library = None


def load():
    """The checked library, loaded on first use."""
    global _library
    with _lock:
        if _library is None:
            cdll, path = _open()
            lib = Library(cdll, path)
            check_compatible(lib)
            _library = lib
        return _library
