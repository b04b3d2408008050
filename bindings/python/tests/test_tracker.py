"""The friendly layer against the real library: frames in, states out, errors."""
import os
import threading

import numpy as np
import pytest

import facetrack
from facetrack import _native as n
from facetrack.tracker import _as_pushable, PixelFormat


def gray(h=48, w=64):
    return (np.arange(h * w, dtype=np.uint32).reshape(h, w) * 7 % 251).astype(np.uint8)


def test_push_gray_bgr_bgra_publishes_states():
    with facetrack.Tracker() as t:
        t.push(gray(), timestamp_us=1000)
        t.push(np.dstack([gray()] * 3), timestamp_us=2000)
        t.push(np.dstack([gray()] * 4), format="rgba", timestamp_us=3000)
        s = t.state()
        assert s.frame_index == 3 and s.timestamp_us == 3000
        assert t.stats().frames_processed == 3


def test_state_is_a_dataclass_of_numpy_arrays_with_named_aus():
    with facetrack.Tracker() as t:
        t.push(gray())
        s = t.state()
    assert s.rotation_deg.shape == (3,) and s.quaternion.shape == (4,)
    assert s.landmarks.shape == (68, 2) and s.au.shape == (n.FT_AU_COUNT,)
    assert list(s.aus) == facetrack.au_names()
    assert isinstance(s.tracking, facetrack.Tracking)
    if not s.is_tracking:  # the header's promise: no value that was not measured
        assert not s.rotation_deg.any() and not s.au.any() and not s.landmarks.any()
        assert s.landmark_visible.shape == (68,) and not s.landmark_visible.any()


def test_au_enum_matches_library_names():
    assert [a.name.lower() for a in facetrack.AU] == facetrack.au_names()


def test_row_strided_views_are_pushed_in_place_others_copied():
    big = np.zeros((100, 120, 3), np.uint8)
    crop = big[10:60, 20:100]           # rows padded, pixels packed: read in place
    assert _as_pushable(crop, PixelFormat.BGR24) is crop
    assert _as_pushable(big[:, ::2], PixelFormat.BGR24) is not big  # pixel stride 6: copied
    flipped = big[::-1]
    pushed = _as_pushable(flipped, PixelFormat.BGR24)
    assert pushed is not flipped and pushed.flags.c_contiguous
    bottom_right = big[50:, 20:]        # stride * rows would run past the buffer: copied
    assert _as_pushable(bottom_right, PixelFormat.BGR24) is not bottom_right
    with facetrack.Tracker() as t:
        for frame in (crop, big[:, ::2], flipped, bottom_right, np.asfortranarray(gray())):
            t.push(frame)
        assert t.state().frame_index == 5


def test_library_errors_are_facetrack_errors_with_status_and_message():
    with facetrack.Tracker() as t:
        with pytest.raises(facetrack.Error) as e:
            t.push(np.zeros((4, 10), np.uint8), format="yuyv")  # width 5 is odd
        assert e.value.status == n.FT_ERR_BAD_DIMENSIONS and e.value.message
        assert e.value.status_name == "FT_ERR_BAD_DIMENSIONS"
    with pytest.raises(facetrack.Error) as e:
        facetrack.Tracker(interpupillary_mm=5)
    assert e.value.status == n.FT_ERR_INVALID_ARGUMENT and "interpupillary_mm" in e.value.message


def test_python_side_mistakes_are_python_errors():
    with facetrack.Tracker() as t:
        with pytest.raises(TypeError):
            t.push(np.zeros((4, 4), np.float32))
        with pytest.raises(ValueError):
            t.push(np.zeros((4, 4, 5), np.uint8))
        with pytest.raises(ValueError):
            t.push(gray(), format="cmyk")
    with pytest.raises(TypeError, match="unknown config field"):
        facetrack.Tracker(no_such_option=1)
    with pytest.raises(ValueError):
        facetrack.Tracker(threading="sometimes")


def test_config_words_reach_the_library():
    with facetrack.Tracker(motion_model="constant_velocity") as t:
        t.push(gray())
        assert t.state().frame_index == 1
    try:
        with facetrack.Tracker(threading="async") as t:
            t.push(gray())
            assert t.state().frame_index <= 1  # newest frame wins: may not be processed yet
    except facetrack.Error as e:  # a build without the worker refuses it by name
        assert e.status == n.FT_ERR_UNSUPPORTED and "threading" in e.message


def test_landmark_views_is_a_config_keyword():
    with facetrack.Tracker(landmark_views=2) as t:
        t.push(gray())
        assert t.state().frame_index == 1
    with pytest.raises(facetrack.Error) as e:
        facetrack.Tracker(landmark_views=3)
    assert e.value.status == n.FT_ERR_INVALID_ARGUMENT and "landmark_views" in e.value.message


def test_planar_yuv_frames():
    h, w = 48, 64
    nv12 = np.zeros((h * 3 // 2, w), np.uint8)
    with facetrack.Tracker() as t:
        t.push(nv12, format="nv12")
        t.push(nv12, format="i420")
        assert t.state().frame_index == 2
        with pytest.raises(ValueError):
            t.push(np.zeros((h + 1, w), np.uint8), format="nv12")


def test_state_callback_runs_for_every_frame_until_removed():
    seen = []
    with facetrack.Tracker() as t:
        t.set_state_callback(lambda s: seen.append(s.frame_index))
        for _ in range(3):
            t.push(gray())
        t.set_state_callback(None)
        t.push(gray())
    assert seen == [1, 2, 3]


def test_state_from_another_thread_while_pushing():
    with facetrack.Tracker() as t:
        stop, indices = threading.Event(), []

        def reader():
            while not stop.is_set():
                indices.append(t.state().frame_index)

        th = threading.Thread(target=reader)
        th.start()
        for _ in range(100):
            t.push(gray())
        stop.set()
        th.join()
    assert indices == sorted(indices)


def test_push_landmarks_checks_its_input():
    with facetrack.Tracker() as t:
        with pytest.raises(ValueError):
            t.push_landmarks(np.zeros((10, 2)), (640, 480))
        with pytest.raises(facetrack.Error) as e:
            t.push_landmarks(np.zeros((68, 2)), (0, 480))
        assert e.value.status == n.FT_ERR_BAD_DIMENSIONS


FACE_PTS = os.path.join(os.path.dirname(__file__), "..", "..", "..", "tests", "data", "lfpw_image_0001.pts")


def read_pts(path):
    """A 300-W .pts file as 0-based (68, 2) pixel coordinates."""
    with open(path) as f:
        body = f.read().split("{")[1].split("}")[0]
    return np.array(body.split(), np.float32).reshape(68, 2) - 1


def test_push_landmarks_takes_the_jaw_convention():
    points = read_pts(FACE_PTS)
    yaws = {}
    for jaw in ("outline", "surface"):
        with facetrack.Tracker() as t:
            for i in range(10):
                t.push_landmarks(points, (448, 448), timestamp_us=(i + 1) * 40000, jaw=jaw)
            s = t.state()
        assert s.is_tracking
        yaws[jaw] = s.rotation_deg.copy()
    assert not np.allclose(yaws["outline"], yaws["surface"])  # the jaw is weighed otherwise
    with facetrack.Tracker() as t:
        with pytest.raises(ValueError):
            t.push_landmarks(points, (448, 448), jaw="silhouette")
        with pytest.raises(facetrack.Error) as e:
            t.push_landmarks(points, (448, 448), jaw=7)
        assert e.value.status == n.FT_ERR_INVALID_ARGUMENT and "jaw_convention" in str(e.value)


def test_push_landmarks_of_a_real_face_gives_a_tracked_pose():
    points = read_pts(FACE_PTS)
    with facetrack.Tracker() as t:
        for i in range(10):
            t.push_landmarks(points, (448, 448), timestamp_us=(i + 1) * 40000)
        s = t.state()
    assert s.is_tracking and s.frame_index == 10
    assert np.all(np.isfinite(s.rotation_deg)) and np.all(np.abs(s.rotation_deg) < 45)  # a near-frontal face
    assert abs(np.linalg.norm(s.quaternion) - 1) < 1e-4
    assert s.translation_mm[2] > 0  # in front of the camera
    assert np.all(s.rotation_std_deg > 0) and np.all(np.isfinite(s.au_std))
    assert set(s.aus) == set(facetrack.au_names())
    assert s.landmark_visible.dtype == bool and s.landmark_visible.all()  # every point was given


def test_camera_on_a_missing_device_fails_cleanly():
    with facetrack.Tracker() as t:
        with pytest.raises(facetrack.Error) as e:
            t.open_camera("/dev/facetrack-no-such-camera")
        assert e.value.status in (n.FT_ERR_NOT_FOUND, n.FT_ERR_UNSUPPORTED), e.value
        with pytest.raises(facetrack.Error) as e:
            t.close_camera()
        assert e.value.status in (n.FT_ERR_WRONG_STATE, n.FT_ERR_UNSUPPORTED)


def test_poll_mouse_freezes_without_a_face():
    try:
        mouse = facetrack.Mouse(sink="poll")
    except facetrack.Error as e:
        assert e.status == n.FT_ERR_UNSUPPORTED  # library built without the head mouse
        pytest.skip(e.message)
    with mouse, facetrack.Tracker() as t:
        t.push(gray())
        seen = []
        mouse.set_callback(seen.append)
        event = mouse.update(t.state())
        assert event.frozen and event.dx == 0 and event.dy == 0
        assert seen == [event]  # the callback gets every event
        mouse.set_callback(None)
        mouse.update(t.state())
        assert len(seen) == 1


def test_hid_mouse_on_a_missing_device_names_the_problem():
    with pytest.raises(facetrack.Error) as e:
        facetrack.Mouse(sink="hid", hid_path="/dev/facetrack-no-such-hidraw")
    assert e.value.status in (n.FT_ERR_NOT_FOUND, n.FT_ERR_PERMISSION, n.FT_ERR_DEVICE), e.value
    assert e.value.message


def test_closed_tracker_refuses_calls():
    t = facetrack.Tracker()
    t.close()
    t.close()
    with pytest.raises(facetrack.Error) as e:
        t.state()
    assert e.value.status == n.FT_ERR_NULL_POINTER


def shut_left_eye(points):
    """The subject's left eye (iBUG 42-47) with its upper lid points lowered onto the lower ones."""
    shut = points.copy()
    for upper, lower in ((43, 47), (44, 46)):
        shut[upper] = shut[lower]
    return shut


def test_a_wink_shows_in_the_eye_events():
    points = read_pts(FACE_PTS)
    with facetrack.Tracker() as t:
        for i in range(10):
            t.push_landmarks(points, (448, 448), timestamp_us=(i + 1) * 40000)
        assert t.state().blink_count.tolist() == [0, 0]
        t.push_landmarks(shut_left_eye(points), (448, 448), timestamp_us=11 * 40000)
        s = t.state()
        assert s.au[facetrack.AU.LEFT_EYE_CLOSED] >= n.FT_EYE_CLOSED_AT > s.au[facetrack.AU.RIGHT_EYE_CLOSED]
        assert s.eye_closed_now.tolist() == [True, False]
        assert s.last_closure_start_us[0] == 11 * 40000
        t.push_landmarks(points, (448, 448), timestamp_us=12 * 40000)
        s = t.state()
    assert s.eye_closed_now.tolist() == [False, False]
    assert s.blink_count.tolist() == [1, 0]
    assert abs(s.last_closure_ms[0] - 40.0) < 1e-3
