"""Real receivers for what `facetrack track --send` puts on the wire.

Each test runs the CLI on the bundled clip with one sender and a UDP socket
listening on 127.0.0.1, then decodes every datagram with an independent
decoder: python-osc for VMC (OSC 1.0 bundles), struct for opentrack's six
doubles, and for OpenSeeFace a port of its Unity receiver's readFromPacket
(OpenSee.cs: the field order, sizes and its own coordinate conversions).
The decoded fields are checked against the states the same run wrote to CSV.
Environment: FACETRACK_CLI (the binary), FACETRACK_CLIP (a video).
"""
import csv
import math
import os
import socket
import struct
import subprocess
import threading
import time

import pytest
from pythonosc.osc_bundle import OscBundle
from pythonosc.osc_message import OscMessage

CLI = os.environ.get("FACETRACK_CLI", "facetrack")
CLIP = os.environ.get("FACETRACK_CLIP", "")
FRAMES = 150

# Apple's 52 ARKit blendshape names (ARFaceAnchor.BlendShapeLocation), typed
# here independently of the library's table.
ARKIT = """eyeBlinkLeft eyeLookDownLeft eyeLookInLeft eyeLookOutLeft eyeLookUpLeft eyeSquintLeft eyeWideLeft
eyeBlinkRight eyeLookDownRight eyeLookInRight eyeLookOutRight eyeLookUpRight eyeSquintRight eyeWideRight
jawForward jawLeft jawRight jawOpen mouthClose mouthFunnel mouthPucker mouthLeft mouthRight mouthSmileLeft
mouthSmileRight mouthFrownLeft mouthFrownRight mouthDimpleLeft mouthDimpleRight mouthStretchLeft
mouthStretchRight mouthRollLower mouthRollUpper mouthShrugLower mouthShrugUpper mouthPressLeft mouthPressRight
mouthLowerDownLeft mouthLowerDownRight mouthUpperUpLeft mouthUpperUpRight browDownLeft browDownRight
browInnerUp browOuterUpLeft browOuterUpRight cheekPuff cheekSquintLeft cheekSquintRight noseSneerLeft
noseSneerRight tongueOut""".split()
VRM = ["Blink_L", "Blink_R", "A", "I", "U", "E", "O"]


class Listener:
    def __init__(self):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(0.05)
        self.port = self.sock.getsockname()[1]
        self.datagrams = []
        self.stop = False
        self.thread = threading.Thread(target=self._run)
        self.thread.start()

    def _run(self):
        while not self.stop:
            try:
                self.datagrams.append(self.sock.recv(65536))
            except socket.timeout:
                pass

    def close(self):
        time.sleep(0.2)
        self.stop = True
        self.thread.join()
        self.sock.close()


def check_accounting(log, received):
    """Every frame is accounted for (sent, skipped, or replaced by a newer one
    before the sender thread took it: the newest frame wins, so on a busy machine
    not every frame is sent), and nothing arrives that was not sent."""
    import re
    replaced = int(re.search(r"senders: (\d+) frames replaced", log).group(1))
    m = re.search(r"sent to \S+: (\d+) frames, (\d+) datagrams, (\d+) bytes, (\d+) skipped", log)
    sent, datagrams, skipped = int(m.group(1)), int(m.group(2)), int(m.group(4))
    assert sent + skipped + replaced == FRAMES, log
    assert 0 < received <= datagrams, (received, datagrams)
    return sent


def run_cli(tmp_path, url, extra=()):
    states = tmp_path / "states.csv"
    blends = tmp_path / "blend.csv"
    out = subprocess.run([CLI, "track", CLIP, "--max-frames", str(FRAMES), "--send", url, "--send-rate", "0",
                          "--csv", str(states), "--blendshapes", str(blends), "--quiet", *extra],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr + out.stdout
    with open(states) as f:
        rows = [r for r in csv.DictReader(f)]
    with open(blends) as f:
        blend_rows = {int(r["frame"]): r for r in csv.DictReader(f)}
    return rows, blend_rows, out.stdout


@pytest.fixture
def listener():
    l = Listener()
    yield l
    if not l.stop:
        l.close()


def tracked(rows):
    return [r for r in rows if r["tracking"] == "2"]


def test_vmc_bundles_decode_with_python_osc(tmp_path, listener):
    rows, blend_rows, log = run_cli(tmp_path, f"vmc://127.0.0.1:{listener.port}")
    listener.close()
    assert f"sending: vmc://127.0.0.1:{listener.port} -> 127.0.0.1:{listener.port}" in log
    assert listener.datagrams, "nothing received"
    frames, current = [], None
    for d in listener.datagrams:
        assert len(d) < 1500
        assert OscBundle.dgram_is_bundle(d)
        for content in OscBundle(d):
            assert isinstance(content, OscMessage)
            if content.address == "/VMC/Ext/T":
                current = [content]
                frames.append(current)
            else:
                current.append(content)
    # /VMC/Ext/T counts seconds from the first frame the sender was offered (the
    # first row, unless the sender thread skipped it): find that row.
    def rows_by_time(t0):
        return {round((int(r["timestamp_us"]) - t0) / 1e6, 3): r for r in rows}
    times = [round(m[0].params[0], 3) for m in frames]
    by_time = max((rows_by_time(int(r["timestamp_us"])) for r in rows[:10]),
                  key=lambda table: sum(t in table for t in times))
    assert all(t in by_time for t in times)
    checked = 0
    for msgs in frames:
        addresses = [m.address for m in msgs]
        ok = msgs[-1]
        assert ok.address == "/VMC/Ext/OK" and ok.params[:3] == [1, 3, 0]
        row = by_time[round(msgs[0].params[0], 3)]  # /VMC/Ext/T: seconds since the first frame
        assert ok.params[3] == (1 if row["tracking"] == "2" else 0)
        if row["tracking"] != "2":
            assert addresses == ["/VMC/Ext/T", "/VMC/Ext/OK"]
            continue
        root = next(m for m in msgs if m.address == "/VMC/Ext/Root/Pos")
        assert root.params == ["root", 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
        bones = {m.params[0]: m.params[1:] for m in msgs if m.address == "/VMC/Ext/Bone/Pos"}
        assert set(bones) == {"Neck", "Head"}
        for b in bones.values():
            assert len(b) == 7 and abs(math.sqrt(sum(v * v for v in b[3:])) - 1) < 1e-4
        tra = next(m for m in msgs if m.address == "/VMC/Ext/Tra/Pos").params
        # metres, Unity's y up: the camera frame's y (down) flips, z stays the distance.
        assert tra[0] == "facetrack_head"
        assert abs(tra[1] - float(row["tx_mm"]) / 1000) < 2e-6
        assert abs(tra[2] + float(row["ty_mm"]) / 1000) < 2e-6
        assert abs(tra[3] - float(row["tz_mm"]) / 1000) < 2e-6
        # Neck and head each take half of the turn: a subject turning to their own
        # left (yaw > 0) turns the avatar about Unity's -Y.
        yaw = float(row["yaw"])
        if abs(yaw) > 5:
            assert math.copysign(1, bones["Head"][4]) == -math.copysign(1, yaw)
        values = {m.params[0]: m.params[1] for m in msgs if m.address == "/VMC/Ext/Blend/Val"}
        blend = blend_rows[int(row["frame"])]
        if blend["valid"] == "1":
            assert set(values) == set(ARKIT) | set(VRM)
            assert all(0.0 <= v <= 1.0 for v in values.values())
            for name in ARKIT:
                assert abs(values[name] - float(blend[name])) < 1e-4, name
            assert addresses.index("/VMC/Ext/Blend/Apply") > max(
                i for i, a in enumerate(addresses) if a == "/VMC/Ext/Blend/Val")
            checked += 1
    check_accounting(log, len(listener.datagrams))
    assert checked > 0  # every received frame with blendshapes was checked above


def test_opentrack_six_doubles_match_the_states(tmp_path, listener):
    rows, _, log = run_cli(tmp_path, f"opentrack://127.0.0.1:{listener.port}")
    listener.close()
    good = tracked(rows)
    check_accounting(log, len(listener.datagrams))
    for d in listener.datagrams:
        assert len(d) == 48
        x, y, z, yaw, pitch, roll = struct.unpack("<6d", d)
        assert all(math.isfinite(v) for v in (x, y, z, yaw, pitch, roll))
        # Some tracked state of this run, in cm (y up) and degrees.
        match = [r for r in good if abs(float(r["tx_mm"]) / 10 - x) < 1e-3 and abs(-float(r["ty_mm"]) / 10 - y) < 1e-3
                 and abs(float(r["tz_mm"]) / 10 - z) < 1e-3 and abs(float(r["yaw"]) - yaw) < 1e-3
                 and abs(float(r["pitch"]) - pitch) < 1e-3 and abs(float(r["roll"]) - roll) < 1e-3]
        assert match, (x, y, z, yaw, pitch, roll)
        assert 20 < z < 300  # a face at 20 cm .. 3 m


OSF_SIZE = 8 + 4 + 2 * 4 + 2 * 4 + 1 + 4 + 3 * 4 + 3 * 4 + 4 * 4 + 4 * 68 + 4 * 2 * 68 + 4 * 3 * 70 + 4 * 14


def read_osf(b, o):
    """OpenSee.cs readFromPacket, field by field (its Unity conversions included)."""
    f = {}
    f["time"], = struct.unpack_from("<d", b, o); o += 8
    f["id"], = struct.unpack_from("<i", b, o); o += 4
    f["resolution"] = struct.unpack_from("<2f", b, o); o += 8
    f["right_open"], f["left_open"] = struct.unpack_from("<2f", b, o); o += 8
    f["got3d"] = b[o] != 0; o += 1
    f["fit_error"], = struct.unpack_from("<f", b, o); o += 4
    f["raw_quaternion"] = struct.unpack_from("<4f", b, o); o += 16  # x, y, z, w
    ex, ey, ez = struct.unpack_from("<3f", b, o); o += 12
    f["raw_euler"] = (ex, -ey, ez)  # readVector3 negates y

    def cs_mod(a, m):  # C#'s % keeps the dividend's sign
        return math.fmod(a, m)
    f["rotation"] = (-cs_mod(f["raw_euler"][0] + 180, 360), f["raw_euler"][1], cs_mod(f["raw_euler"][2] - 90, 360))
    x, y, z = struct.unpack_from("<3f", b, o); o += 12
    f["translation"] = (-y, x, -z)
    f["confidence"] = struct.unpack_from("<68f", b, o); o += 4 * 68
    pts = struct.unpack_from("<136f", b, o); o += 4 * 136
    f["points"] = [(pts[2 * i], pts[2 * i + 1]) for i in range(68)]
    p3 = struct.unpack_from("<210f", b, o); o += 4 * 210
    f["points3d"] = [(p3[3 * i], -p3[3 * i + 1], p3[3 * i + 2]) for i in range(70)]
    f["features"] = struct.unpack_from("<14f", b, o); o += 4 * 14
    return f, o


def test_osf_packets_parse_as_openseefaces_receiver_does(tmp_path, listener):
    start = time.time()
    rows, _, log = run_cli(tmp_path, f"osf://127.0.0.1:{listener.port}")
    listener.close()
    good = tracked(rows)
    assert OSF_SIZE == 1785
    check_accounting(log, len(listener.datagrams))
    poses = []
    for d in listener.datagrams:
        assert len(d) % OSF_SIZE == 0 and len(d) > 0
        f, end = read_osf(d, 0)
        assert end == OSF_SIZE
        assert start - 1 < f["time"] < time.time() + 1
        assert f["id"] == 0 and f["got3d"]
        assert f["resolution"] == (400.0, 300.0)
        assert 0 <= f["right_open"] <= 1 and 0 <= f["left_open"] <= 1
        assert abs(math.sqrt(sum(v * v for v in f["raw_quaternion"])) - 1) < 1e-4
        for x, y in f["points"]:
            assert -50 < x < 450 and -50 < y < 350
        # OpenSeeFace's point 58 and 62 are the mouth corners, 62 on the image right;
        # 66 and 67 the pupils, between their eye's corners 36-39 and 42-45.
        assert f["points"][62][0] > f["points"][58][0]
        assert f["points"][36][0] < f["points"][66][0] < f["points"][39][0]
        assert f["points"][42][0] < f["points"][67][0] < f["points"][45][0]
        # Nose tip (30) is the model's origin; the translation is a head 25 cm .. 2.5 m away.
        assert all(abs(v) < 1e-4 for v in f["points3d"][30])
        assert 2 < -f["translation"][2] < 20  # OpenSeeFace units (~12 cm each)
        assert all(-1 <= v <= 1 for v in f["features"])
        poses.append((f["raw_quaternion"], f["raw_euler"]))
    # The pose, read back the way docs/output.md says it was written: OpenSeeFace's
    # quaternion is that of the transposed matrix R_osf = S R M (S swaps the image
    # axes to OpenSeeFace's (row, column), M mirrors x to its model's), and its Euler
    # angles are OpenCV's RQDecomp3x3 of R_osf, as OpenSeeFace computes them.
    import numpy as np
    import cv2
    S = np.array([[0, 1, 0], [1, 0, 0], [0, 0, 1]], float)
    M = np.diag([-1.0, 1.0, 1.0])
    states = [np.array([float(r[k]) for k in ("qw", "qx", "qy", "qz")]) for r in good]
    for (x, y, z, w), (ex, ey, ez) in poses:
        r_t = quat_matrix(w, x, y, z)  # the quaternion of R_osf's transpose
        r_osf = r_t.T
        euler = cv2.RQDecomp3x3(r_osf)[0]
        assert np.allclose(euler, (ex, -ey, ez), atol=0.05), (euler, (ex, -ey, ez))
        r_ft = S.T @ r_osf @ M
        q = matrix_quat(r_ft)
        assert min(min(np.abs(q - s).max(), np.abs(q + s).max()) for s in states) < 2e-3


def quat_matrix(w, x, y, z):
    import numpy as np
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_quat(m):
    import numpy as np
    w = math.sqrt(max(0.0, 1 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + m[0, 0] - m[1, 1] - m[2, 2])) / 2, m[2, 1] - m[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - m[0, 0] + m[1, 1] - m[2, 2])) / 2, m[0, 2] - m[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - m[0, 0] - m[1, 1] + m[2, 2])) / 2, m[1, 0] - m[0, 1])
    return np.array([w, x, y, z])


def test_bad_url_and_unknown_host_exit_with_a_message(tmp_path):
    out = subprocess.run([CLI, "track", CLIP, "--max-frames", "1", "--send", "vmc://localhost:0"],
                         capture_output=True, text=True)
    assert out.returncode == 1 and "port must be a number in 1..65535" in out.stderr, out.stderr
    out = subprocess.run([CLI, "track", CLIP, "--max-frames", "1", "--send", "osf://no-such-host.invalid"],
                         capture_output=True, text=True)
    assert out.returncode == 1 and "cannot resolve host 'no-such-host.invalid'" in out.stderr, out.stderr


def test_absent_receiver_costs_only_counted_errors(tmp_path):
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    port = probe.getsockname()[1]
    probe.close()
    rows, _, log = run_cli(tmp_path, f"vmc://127.0.0.1:{port}")
    assert len(rows) == FRAMES
    assert "send errors" in log and "refused a datagram" in log, log
