"""Blendshapes and senders through the friendly layer."""
import os
import socket
import struct
import time

import pytest

import facetrack
from facetrack import _native as n

HERE = os.path.dirname(os.path.abspath(__file__))
FACE_PTS = os.path.join(HERE, "..", "..", "..", "tests", "data", "lfpw_image_0001.pts")


def read_pts(path):
    with open(path) as f:
        body = f.read().split("{")[1].split("}")[0]
    values = [float(v) - 1 for v in body.split()]
    return [values[i:i + 2] for i in range(0, 136, 2)]


def test_blendshape_names_are_apples_52():
    names = facetrack.blendshape_names()
    assert len(names) == 52 and names[0] == "eyeBlinkLeft" and names[n.FT_BS_JAW_OPEN] == "jawOpen"
    assert names[-1] == "tongueOut"


def test_resting_face_reads_near_zero_after_the_neutral():
    import numpy as np
    points = np.array(read_pts(FACE_PTS), np.float32)
    with facetrack.Tracker() as t:
        frames = 60 + n.FT_BLENDSHAPE_NEUTRAL_FRAMES + 5  # the shape registers within 60 frames
        for i in range(frames):
            t.push_landmarks(points, (448, 448), timestamp_us=(i + 1) * 33333)
        b = t.blendshapes()
        assert b.valid and b.neutral_ready and b.frame_index == frames
        assert max(b.values.values()) < 0.1
        t.capture_neutral()
        t.push_landmarks(points, (448, 448), timestamp_us=10_000_000)
        assert not t.blendshapes().valid


def test_opentrack_sender_reaches_a_socket_and_counts():
    import numpy as np
    points = np.array(read_pts(FACE_PTS), np.float32)
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    rx.settimeout(2)
    with facetrack.Tracker() as t:
        sid = t.add_sender(f"opentrack://127.0.0.1:{rx.getsockname()[1]}", max_rate_hz=0)
        t.push_landmarks(points, (448, 448), timestamp_us=40000)
        data = rx.recv(100)
        x, y, z, yaw, pitch, roll = struct.unpack("<6d", data)
        s = t.state()
        assert abs(z - s.translation_mm[2] / 10) < 1e-3 and abs(yaw - s.rotation_deg[0]) < 1e-4
        for _ in range(100):
            info = t.sender_info(sid)
            if info.packets_sent:
                break
            time.sleep(0.01)
        assert info.address.startswith("127.0.0.1:") and info.packets_sent == 1 and info.bytes_sent == 48
        assert t.stats().sender_packets_sent == 1
        t.remove_sender(sid)
        with pytest.raises(facetrack.Error) as e:
            t.sender_info(sid)
        assert e.value.status == n.FT_ERR_NOT_FOUND
    rx.close()


def test_bad_sender_url_is_an_error_with_a_message():
    with facetrack.Tracker() as t:
        with pytest.raises(facetrack.Error) as e:
            t.add_sender("vmc://host:70000")
        assert e.value.status == n.FT_ERR_INVALID_ARGUMENT and "1..65535" in str(e.value)
