"""Shared pieces of the peer benchmark: 300-W files, NME metrics, and the Python peers.

Each peer is a small class with the same two entry points so the harness treats
them alike:
  detect(gray, rgb) -> box or None          (x, y, w, h) in pixels, its own detector
  fit(gray, rgb, box) -> (N x 2 points, model_ms)
  box_from_points(points) -> the box its natural tracking loop feeds the next frame
All points are 0-based pixel coordinates. Every peer runs on one thread.
"""
from __future__ import annotations

import math
import os
import time
from pathlib import Path

import numpy as np

N_POINTS = 68
LEFT_OUTER_EYE, RIGHT_OUTER_EYE = 36, 45  # 0-based, 300-W inter-ocular convention
FAIL_THRESHOLD = 0.08

# OpenSeeFace's 66 points are the 68-point markup without the inner mouth corners
# (60, 64), but its mouth points are ordered differently from the iBUG list: measured
# here (mean distance of each output point to each ground-truth point on test faces,
# and an overlay), its points 48-52 are the upper outer lip 49-53, 53-57 the lower
# outer lip 55-59, 58 and 62 the mouth corners 48 and 54, 59-61 the inner upper lip
# 61-63, 63-65 the inner lower lip 65-67. OSF_TO_IBUG[k] = iBUG index of its point k.
OSF_TO_IBUG = (list(range(48)) + [49, 50, 51, 52, 53, 55, 56, 57, 58, 59, 48, 61, 62, 63, 54, 65, 66, 67])

# Points whose meaning is the same in the iBUG 68 markup and the MediaPipe 468 mesh:
# outer and inner eye corners, nose tip, mouth corners. (iBUG index, mesh index.)
# Annotation conventions still differ (e.g. where a corner is clicked), so an NME on
# these points is indicative; every peer is scored on the same 7 points for that column.
ANATOMICAL_7 = [(36, 33), (39, 133), (42, 362), (45, 263), (30, 1), (48, 61), (54, 291)]
IBUG_7 = [i for i, _ in ANATOMICAL_7]
MESH_7 = [m for _, m in ANATOMICAL_7]


def now_ms() -> float:
    """CPU time of the calling thread, in ms. Every peer runs on one thread (checked:
    ONNX Runtime with one intra-op thread, LiteRT with one thread, dlib and OpenCV with
    setNumThreads(1) compute on the caller's thread), and on a shared machine CPU time
    is not inflated by other jobs taking the core, as wall time is."""
    return time.thread_time_ns() / 1e6


# --------------------------------------------------------------------- 300-W files
def read_pts(path: Path) -> np.ndarray:
    """A 300-W .pts file as 0-based points (the files are 1-based)."""
    lines = path.read_text().splitlines()
    start = lines.index("{") + 1
    end = lines.index("}", start)
    pts = np.array([[float(v) for v in line.split()[:2]] for line in lines[start:end]])
    if pts.shape != (N_POINTS, 2):
        raise ValueError(f"{path}: expected 68 points, got {pts.shape[0]}")
    return pts - 1.0


def write_pts(path: Path, pts: np.ndarray) -> None:
    body = "\n".join(f"{x + 1.0:.3f} {y + 1.0:.3f}" for x, y in pts)
    path.write_text(f"version: 1\nn_points:  {len(pts)}\n{{\n{body}\n}}\n")


def test_faces(folder: Path) -> list[tuple[str, Path, np.ndarray]]:
    out = []
    for img in sorted(folder.glob("*.jpg")):
        pts = img.with_suffix(".pts")
        if pts.exists():
            out.append((img.stem, img, read_pts(pts)))
    return out


# --------------------------------------------------------------------- metrics
def nme(pred: np.ndarray, gt: np.ndarray, pred_idx, gt_idx) -> float:
    """Mean point-to-point error over the chosen points / outer-eye-corner distance."""
    iod = float(np.linalg.norm(gt[LEFT_OUTER_EYE] - gt[RIGHT_OUTER_EYE]))
    d = np.linalg.norm(pred[pred_idx] - gt[gt_idx], axis=1)
    return float(d.mean() / iod)


def summarise(errors: list[float | None], threshold: float = FAIL_THRESHOLD) -> dict:
    """Mean/median over faces found; failure rate, AUC and CED count misses as failures."""
    found = np.array([e for e in errors if e is not None], dtype=float)
    total = len(errors)
    misses = total - len(found)
    if len(found) == 0:
        return {"faces": total, "misses": misses, "mean": math.nan, "median": math.nan,
                "failure": 1.0, "auc": 0.0}
    failures = int((found > threshold).sum()) + misses
    # AUC of the CED curve on [0, threshold], normalised: the mean over all faces of
    # (threshold - min(e, threshold)) / threshold, a miss counting 0.
    auc = float(np.clip(1.0 - found / threshold, 0.0, 1.0).sum() / total)
    return {"faces": total, "misses": misses, "mean": float(found.mean()),
            "median": float(np.median(found)), "failure": failures / total, "auc": auc}


def ced_curve(errors: list[float | None], threshold: float = FAIL_THRESHOLD, steps: int = 161):
    xs = np.linspace(0.0, threshold, steps)
    found = np.array([e for e in errors if e is not None], dtype=float)
    ys = [(found <= x).sum() / max(len(errors), 1) for x in xs]
    return xs, np.array(ys)


# Which detection a peer keeps when its detector finds several faces. "largest" is what
# facetrack's own `landmarks` command does, so it is the default for every peer;
# "centre" keeps the one nearest the image centre, where each test crop has its
# annotated face. bench/peers/peers.sh sets it for the whole run (PEERS_PICK).
PICK_RULE = "largest"


def pick_face(boxes, shape):
    if PICK_RULE == "centre":
        h, w = shape[:2]
        return min(boxes, key=lambda b: (b[0] + b[2] / 2 - w / 2) ** 2 + (b[1] + b[3] / 2 - h / 2) ** 2)
    return max(boxes, key=lambda b: b[2] * b[3])


def square_box(cx: float, cy: float, side: float) -> tuple[float, float, float, float]:
    return (cx - side / 2.0, cy - side / 2.0, side, side)


def points_bbox(pts: np.ndarray) -> tuple[float, float, float, float]:
    x0, y0 = pts.min(axis=0)
    x1, y1 = pts.max(axis=0)
    return (float(x0), float(y0), float(x1 - x0), float(y1 - y0))


# --------------------------------------------------------------------- dlib
class DlibPeer:
    """dlib's HOG detector + 68-point ensemble-of-trees predictor (Debian libdlib-data)."""

    name = "dlib 68 (as shipped)"
    model_path = "/usr/share/dlib/shape_predictor_68_face_landmarks.dat"

    def __init__(self):
        import dlib
        self.dlib = dlib
        self.detector = dlib.get_frontal_face_detector()
        self.predictor = dlib.shape_predictor(self.model_path)
        self.box_ratio = None  # detector box relative to the shape's bbox, for tracking

    def detect_all(self, gray):
        """Every HOG detection at the image's own scale (no upsampling: the test faces are large)."""
        return [(d.left(), d.top(), d.width(), d.height()) for d in self.detector(gray, 0)]

    def detect(self, gray, rgb):
        """Of several detections, the one PICK_RULE chooses."""
        boxes = self.detect_all(gray)
        return pick_face(boxes, gray.shape) if boxes else None

    def fit(self, gray, rgb, box):
        x, y, w, h = box
        rect = self.dlib.rectangle(int(round(x)), int(round(y)), int(round(x + w)), int(round(y + h)))
        t0 = now_ms()
        shape = self.predictor(gray, rect)
        ms = now_ms() - t0
        pts = np.array([[p.x, p.y] for p in shape.parts()], dtype=float)
        return pts, ms

    def remember_detection(self, box, pts):
        """Keep how the detector box sits on the shape, so tracking can rebuild it."""
        bx, by, bw, bh = points_bbox(pts)
        x, y, w, h = box
        self.box_ratio = ((x - bx) / bw, (y - by) / bh, w / bw, h / bh)

    def box_from_points(self, pts):
        bx, by, bw, bh = points_bbox(pts)
        rx, ry, rw, rh = self.box_ratio
        return (bx + rx * bw, by + ry * bh, rw * bw, rh * bh)


# --------------------------------------------------------------------- OpenSeeFace
class OpenSeeFacePeer:
    """OpenSeeFace landmark model 0 (66 points, ONNX), decoded as its NOTES.md says.

    Its own detector is not run: the face box comes from dlib's HOG detector at start,
    then (tracking) from the bounding box of its own previous landmarks, as upstream."""

    name = "OpenSeeFace model 0"
    mean = np.array([0.485, 0.456, 0.406], dtype=np.float32)
    std = np.array([0.229, 0.224, 0.225], dtype=np.float32)

    def __init__(self, model_path: Path):
        import cv2
        import onnxruntime as ort
        self.cv2 = cv2
        opts = ort.SessionOptions()
        opts.intra_op_num_threads = 1
        opts.inter_op_num_threads = 1
        opts.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
        self.session = ort.InferenceSession(str(model_path), opts, providers=["CPUExecutionProvider"])
        self.input_name = self.session.get_inputs()[0].name
        self.confidence = 0.0

    def preprocess(self, rgb, box):
        x, y, w, h = box
        H, W = rgb.shape[:2]
        x1 = int(max(0, round(x - 0.1 * w)))
        y1 = int(max(0, round(y - 0.125 * h)))
        x2 = int(min(W, round(x + w + 0.1 * w)))
        y2 = int(min(H, round(y + h + 0.125 * h)))
        crop = self.cv2.resize(rgb[y1:y2, x1:x2], (224, 224), interpolation=self.cv2.INTER_LINEAR)
        blob = ((crop.astype(np.float32) / 255.0 - self.mean) / self.std).transpose(2, 0, 1)[None]
        return blob, (x1, y1, (x2 - x1) / 224.0, (y2 - y1) / 224.0)

    @staticmethod
    def logit(p):
        p = np.clip(p, 1e-7, 1.0 - 1e-7)
        return np.log(p / (1.0 - p)) / 16.0

    def decode(self, out, frame):
        x1, y1, sx, sy = frame
        heat = out[0:66].reshape(66, -1)
        m = heat.argmax(axis=1)
        self.confidence = float(heat.max(axis=1).mean())
        row, col = m // 28, m % 28
        idx = np.arange(66)
        off_y = 223.0 * self.logit(out[66:132].reshape(66, -1)[idx, m])
        off_x = 223.0 * self.logit(out[132:198].reshape(66, -1)[idx, m])
        xs = x1 + sx * (223.0 * col / 27.0 + off_x)
        ys = y1 + sy * (223.0 * row / 27.0 + off_y)
        return np.stack([xs, ys], axis=1)

    def fit(self, gray, rgb, box):
        blob, frame = self.preprocess(rgb, box)
        t0 = now_ms()
        out = self.session.run(None, {self.input_name: blob})[0][0]
        ms = now_ms() - t0
        return self.decode(out, frame), ms

    def box_from_points(self, pts):
        return points_bbox(pts)


# --------------------------------------------------------------------- MediaPipe
class MediaPipePeer:
    """MediaPipe face mesh (face_landmark.tflite from mediapipe 0.10.14), run by LiteRT.

    The ROI logic follows MediaPipe's face-mesh graph as documented there: a square
    crop of 1.5 x the face box, rotated so the eye line (mesh points 33 and 263) is
    level, resized to 192 x 192, RGB in [0, 1]. Its BlazeFace detector is not run: the
    first box comes from dlib's HOG detector, later ones from its own landmarks."""

    name = "MediaPipe face mesh"

    def __init__(self, model_path: Path):
        import cv2
        from ai_edge_litert.interpreter import Interpreter
        self.cv2 = cv2
        self.interp = Interpreter(model_path=str(model_path), num_threads=1)
        self.interp.allocate_tensors()
        self.input_index = self.interp.get_input_details()[0]["index"]
        outs = self.interp.get_output_details()
        self.mesh_index = next(o["index"] for o in outs if int(np.prod(o["shape"])) == 1404)
        self.score_index = next(o["index"] for o in outs if int(np.prod(o["shape"])) == 1)
        self.presence = 0.0
        self.angle = 0.0

    def roi_from_box(self, box):
        x, y, w, h = box
        return (x + w / 2.0, y + h / 2.0, 1.5 * max(w, h), 0.0)

    def roi_from_mesh(self, mesh):
        x0, y0 = mesh.min(axis=0)
        x1, y1 = mesh.max(axis=0)
        d = mesh[263] - mesh[33]
        angle = math.atan2(d[1], d[0])
        return ((x0 + x1) / 2.0, (y0 + y1) / 2.0, 1.5 * max(x1 - x0, y1 - y0), angle)

    def crop(self, rgb, roi):
        cx, cy, side, angle = roi
        ex = np.array([math.cos(angle), math.sin(angle)]) * side
        ey = np.array([-math.sin(angle), math.cos(angle)]) * side
        c = np.array([cx, cy])
        src = np.float32([c - ex / 2 - ey / 2, c + ex / 2 - ey / 2, c - ex / 2 + ey / 2])
        dst = np.float32([[0, 0], [192, 0], [0, 192]])
        m = self.cv2.getAffineTransform(src, dst)
        patch = self.cv2.warpAffine(rgb, m, (192, 192), flags=self.cv2.INTER_LINEAR,
                                    borderMode=self.cv2.BORDER_CONSTANT)
        return patch, self.cv2.invertAffineTransform(m)

    def run_roi(self, rgb, roi):
        patch, back = self.crop(rgb, roi)
        blob = (patch.astype(np.float32) / 255.0)[None]
        t0 = now_ms()
        self.interp.set_tensor(self.input_index, blob)
        self.interp.invoke()
        raw = self.interp.get_tensor(self.mesh_index).reshape(468, 3)
        score = float(self.interp.get_tensor(self.score_index).reshape(-1)[0])
        ms = now_ms() - t0
        self.presence = 1.0 / (1.0 + math.exp(-score))
        uv1 = np.concatenate([raw[:, :2], np.ones((468, 1))], axis=1)
        return uv1 @ back.T, ms

    def fit(self, gray, rgb, box):
        """One pass from a detector box (no rotation)."""
        return self.run_roi(rgb, self.roi_from_box(box))

    def fit_roi(self, rgb, roi):
        return self.run_roi(rgb, roi)


def set_single_thread():
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "TF_NUM_INTRAOP_THREADS",
                "TF_NUM_INTEROP_THREADS", "OPENCV_FOR_THREADS_NUM"):
        os.environ[var] = "1"
    import cv2
    cv2.setNumThreads(1)
