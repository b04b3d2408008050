"""Library lookup and the load-time version / struct-size checks."""
import ctypes
import os
import subprocess
import sys

import pytest

import facetrack
from facetrack import _loader, _native as n

PKG_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_loads_and_matches_the_built_library():
    lib = facetrack.native_library()
    assert facetrack.library_version() == facetrack.__version__
    for which, struct in n.STRUCT_IDS.items():
        assert lib.ft_struct_size(which) == ctypes.sizeof(struct), struct.__name__
    assert lib.ft_struct_size(n.FT_STRUCT_COUNT) == 0


def test_every_struct_id_is_checked():
    assert sorted(n.STRUCT_IDS) == list(range(n.FT_STRUCT_COUNT))


def test_refuses_a_struct_size_mismatch_with_a_clear_message():
    lib = facetrack.native_library()
    with pytest.raises(facetrack.LibraryMismatch, match=r"ft_frame: library \d+ bytes, binding \d+ bytes"):
        _loader.check_compatible(lib, {n.FT_STRUCT_STATE: n.ft_frame})


def test_refuses_a_library_of_another_version():
    class OtherVersion:
        path = "libfacetrack-other.so"

        def ft_version(self):
            return n.FT_MAKE_VERSION(n.FT_VERSION_MAJOR + 1, 0, 0)

    with pytest.raises(facetrack.LibraryMismatch, match="this binding needs"):
        _loader.check_compatible(OtherVersion())


def test_refuses_a_library_without_a_required_function():
    class Old:  # a CDLL stand-in that exports nothing but ft_version
        ft_version = ctypes.CFUNCTYPE(ctypes.c_uint32)(lambda: n.FT_VERSION)

    with pytest.raises(facetrack.LibraryMismatch, match=r"old.so does not export ft_\w+: it is older"):
        _loader.Library(Old(), "old.so")


def test_functions_absent_from_the_library_fail_only_when_called():
    class Partial:  # exports the required functions only
        pass

    real = facetrack.native_library()
    p = Partial()
    for name in n.REQUIRED:
        setattr(p, name, getattr(real, name))
    lib = _loader.Library(p, "partial.so")
    with pytest.raises(facetrack.Error) as e:
        lib.ft_camera_open(None, None)
    assert e.value.status == n.FT_ERR_UNSUPPORTED and "ft_camera_open" in e.value.message


def test_bad_facetrack_library_path_says_what_to_do():
    env = dict(os.environ, FACETRACK_LIBRARY="/nonexistent/libfacetrack.so")
    r = subprocess.run([sys.executable, "-c", "import facetrack; facetrack.Tracker()"], cwd=PKG_ROOT,
                       env=env, capture_output=True, text=True)
    assert r.returncode != 0
    assert "FACETRACK_LIBRARY is set but does not load" in r.stderr


def test_finds_a_library_copied_next_to_the_package(tmp_path):
    import shutil
    built = os.environ.get("FACETRACK_LIBRARY")
    if not built:
        pytest.skip("needs FACETRACK_LIBRARY to know which library to copy")
    shutil.copytree(os.path.join(PKG_ROOT, "facetrack"), tmp_path / "facetrack")
    shutil.copy(built, tmp_path / "facetrack" / "libfacetrack.so.0")
    env = {k: v for k, v in os.environ.items() if k not in ("FACETRACK_LIBRARY", "LD_LIBRARY_PATH")}
    r = subprocess.run([sys.executable, "-c", "import facetrack; print(facetrack.native_library().path)"],
                       cwd=tmp_path, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == str(tmp_path / "facetrack" / "libfacetrack.so.0")
