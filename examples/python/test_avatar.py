"""The avatar follows the state: head turn, eyelids and mouth move the drawing the
documented way (header conventions), and an untracked state draws the neutral face."""
import math
import os
import sys
import types

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import avatar  # noqa: E402

NAMES = ["upper_lip_raiser", "jaw_drop", "lip_stretcher", "brow_lowerer", "lip_corner_depressor",
         "outer_brow_raiser", "eyes_closed", "lid_tightener", "nose_wrinkler", "lip_presser",
         "upper_lid_raiser", "left_eye_closed", "right_eye_closed"]
SIZE = 200
SIDEBAR = 104


def quaternion(yaw, pitch, roll):
    """{w, x, y, z} of R = R0 Ry(yaw) Rx(-pitch) Rz(roll) (include/facetrack.h)."""
    def axis_angle(axis, deg):
        h = math.radians(deg) / 2
        return np.array([math.cos(h)] + [math.sin(h) * a for a in axis])

    def mul(a, b):
        w1, x1, y1, z1 = a
        w2, x2, y2, z2 = b
        return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])

    r0 = np.array([0.0, 1.0, 0.0, 0.0])  # diag(1, -1, -1): 180 degrees about x
    q = mul(mul(mul(r0, axis_angle((0, 1, 0), yaw)), axis_angle((1, 0, 0), -pitch)), axis_angle((0, 0, 1), roll))
    return q if q[0] >= 0 else -q


def state(yaw=0.0, pitch=0.0, roll=0.0, tracking=True, **aus):
    au = {n: 0.0 for n in NAMES}
    au.update(aus)
    return types.SimpleNamespace(is_tracking=tracking, quaternion=quaternion(yaw, pitch, roll), aus=au,
                                 rotation_deg=np.array([yaw, pitch, roll]))


def head(img):
    return img[:, SIDEBAR:].astype(int)


def centroid(img, colour, tol=40):
    mask = np.abs(head(img) - np.array(colour)).sum(axis=2) < tol
    ys, xs = np.nonzero(mask)
    if not len(xs):
        return None, None, 0
    return xs.mean(), ys.mean(), mask.sum()


def test_quaternion_helper_matches_the_header_convention():
    assert np.allclose(avatar.quaternion_matrix(quaternion(0, 0, 0)), avatar.R0)


def test_yaw_moves_the_face_toward_the_image_side_the_header_says():
    a = avatar.Avatar(SIZE)
    left_turn = centroid(a.render(state(yaw=25)), avatar.IRIS)[0]   # subject turns to own left
    right_turn = centroid(a.render(state(yaw=-25)), avatar.IRIS)[0]
    assert left_turn > right_turn + 10  # yaw > 0: the face moves to the image right


def test_pitch_up_moves_the_face_up():
    a = avatar.Avatar(SIZE)
    up = centroid(a.render(state(pitch=20)), avatar.LIP)[1]
    down = centroid(a.render(state(pitch=-20)), avatar.LIP)[1]
    assert up < down - 5


def test_jaw_drop_opens_the_mouth_and_closing_an_eye_hides_its_white():
    a = avatar.Avatar(SIZE)
    closed_mouth = centroid(a.render(state()), avatar.MOUTH, tol=20)[2]
    open_mouth = centroid(a.render(state(jaw_drop=0.8)), avatar.MOUTH, tol=20)[2]
    assert open_mouth > 3 * max(closed_mouth, 1)
    white = np.array(avatar.WHITE)

    def whites(img):  # white pixels on the image left / right half of the head
        m = np.abs(head(img) - white).sum(axis=2) < 30
        half = m.shape[1] // 2
        return m[:, :half].sum(), m[:, half:].sum()

    open_l, open_r = whites(a.render(state()))
    wink_l, wink_r = whites(a.render(state(left_eye_closed=1.0)))
    assert wink_r < 0.2 * open_r   # the subject's left eye is on the image right
    assert wink_l > 0.8 * open_l


def test_untracked_state_draws_the_neutral_face():
    a = avatar.Avatar(SIZE)
    neutral = a.render(state())
    untracked = a.render(state(yaw=40, tracking=False, jaw_drop=1.0))
    assert np.array_equal(head(neutral), head(untracked))


def test_ppm_round_trip():
    import io
    frame = (np.arange(6 * 4 * 3) % 256).astype(np.uint8).reshape(4, 6, 3)
    buf = io.BytesIO()
    avatar.write_ppm(buf, frame)
    avatar.write_ppm(buf, frame[::-1])
    buf.seek(0)
    assert np.array_equal(avatar.read_ppm(buf), frame)
    assert np.array_equal(avatar.read_ppm(buf), frame[::-1])
    assert avatar.read_ppm(buf) is None
