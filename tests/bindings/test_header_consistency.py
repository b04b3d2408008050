"""include/facetrack.h is the one source of truth: both bindings must mirror it.

Fails when any ft_* function, struct, struct field (name, type, array length,
order), callback type or FT_* constant is missing or differs in the Python
ctypes layer or the C# NativeMethods, or when a public struct lacks an
ft_struct_id the load-time size checks use. The mutation tests prove the checker
notices each kind of drift, so a passing run means something.
"""
import glob
import importlib.util
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

import binding_check  # noqa: E402
import header_model  # noqa: E402

HEADER_PATH = os.path.join(ROOT, "include", "facetrack.h")
CS_DIR = os.path.join(ROOT, "bindings", "csharp", "src")


def _load_native():
    """facetrack._native from the source tree, without loading the C library."""
    path = os.path.join(ROOT, "bindings", "python", "facetrack", "_native.py")
    spec = importlib.util.spec_from_file_location("facetrack_native_under_test", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def header_text():
    with open(HEADER_PATH, encoding="utf-8") as f:
        return f.read()


@pytest.fixture(scope="module")
def header(header_text):
    return header_model.parse_header(header_text)


@pytest.fixture(scope="module")
def native():
    return _load_native()


@pytest.fixture(scope="module")
def cs_sources():
    files = sorted(glob.glob(os.path.join(CS_DIR, "*.cs")))
    assert files, "no C# sources found"
    out = []
    for path in files:
        with open(path, encoding="utf-8") as f:
            out.append(f.read())
    return out


def test_header_parser_sees_the_whole_header(header):
    # Guards the checker itself: a parser that reads nothing would pass everything.
    for fn in ("ft_version", "ft_create", "ft_push_frame", "ft_get_state", "ft_camera_open",
               "ft_mouse_update", "ft_struct_size"):
        assert fn in header.functions
    assert {"ft_frame", "ft_config", "ft_state", "ft_landmarks", "ft_stats"} <= set(header.structs)
    state = {f.name: f for f in header.structs["ft_state"]}
    assert state["landmarks"].dims == (68, 2) and state["au"].dims == (13,)
    assert header.constants["FT_ERR_DEVICE_GONE"] == -18
    assert set(header.callbacks) >= {"ft_state_callback", "ft_mouse_callback"}


def test_python_binding_matches_header(header, native):
    problems = binding_check.python_problems(header, native)
    assert not problems, "\n".join(problems)


def test_csharp_binding_matches_header(header, cs_sources):
    problems = binding_check.csharp_problems(header, cs_sources)
    assert not problems, "\n".join(problems)


MUTATIONS = {
    "new function": ("#ifdef __cplusplus\n}", "FT_API ft_status ft_brand_new(ft_tracker *t);\n#ifdef __cplusplus\n}"),
    "field type": ("  float confidence;", "  double confidence;"),
    "field order": ("  float mouth_width_mm, mouth_height_mm;", "  float mouth_height_mm, mouth_width_mm;"),
    "array length": ("  float rotation_deg[3];", "  float rotation_deg[4];"),
    "appended field": ("} ft_state;", "  float gaze_deg[2];\n} ft_state;"),
    "parameter type": ("FT_API const char *ft_au_name(int32_t index);", "FT_API const char *ft_au_name(uint32_t index);"),
    "constant value": ("#define FT_ERR_TIMEOUT             (-17)", "#define FT_ERR_TIMEOUT             (-27)"),
    "new struct": ("/* ---------------------------------------------------- struct sizes */",
                   "typedef struct ft_extra {\n  uint32_t struct_size;\n  int32_t x;\n} ft_extra;\n"
                   "/* ---------------------------------------------------- struct sizes */"),
}


@pytest.mark.parametrize("kind", sorted(MUTATIONS))
def test_checker_notices_header_drift(kind, header_text, native, cs_sources):
    old, new = MUTATIONS[kind]
    assert header_text.count(old) == 1, f"mutation anchor for {kind!r} no longer in the header; update the test"
    mutated = header_model.parse_header(header_text.replace(old, new))
    assert binding_check.python_problems(mutated, native), f"python check missed: {kind}"
    assert binding_check.csharp_problems(mutated, cs_sources), f"csharp check missed: {kind}"


def test_checker_notices_csharp_drift(header, cs_sources):
    joined = "\n".join(cs_sources)
    drifts = [("public static extern IntPtr ft_au_name(int index);", ""),
              ("public static extern IntPtr ft_au_name(int index);", "public static extern string ft_au_name(int index);"),
              ("public static extern void ft_destroy(IntPtr tracker);", "public static extern void ft_destroy(ref ft_frame tracker);"),
              ("SizeConst = 136)] public float[] landmarks;", "SizeConst = 134)] public float[] landmarks;"),
              ("public int tracking;", "public uint tracking;")]
    for old, new in drifts:
        assert joined.count(old) >= 1, f"C# anchor {old!r} not found; update the test"
        assert binding_check.csharp_problems(header, [joined.replace(old, new, 1)]), f"missed: {old} -> {new}"
