#!/usr/bin/env python3
"""How much a shape prior would take off the cross-validated landmark error.

usage: bench/landmarks/landmarks_shape_prior.py CV_DIR NAME [--train DIR]

Reads the pooled held-out predictions of one setting of bench/landmarks/landmarks_cv.sh
(CV_DIR/pool_NAME_m0 and _m1: one cascade, and with the mirrored view). For each
face, the prior is fitted on the annotated training faces outside that face's
fold (what the fold's model was trained on), the predicted shape is aligned to
its mean by a similarity, its deviation along each principal mode k is kept
with weight var_k / (var_k + noise^2) (noise in inter-ocular distances of the
mean; or, for "modes K", the first K modes kept whole and the rest dropped), and
mapped back. Prints the pooled mean NME change, paired, with its standard
error, over all faces and over the LFPW ones, for a grid of settings; "mirrored
shapes" also fits the prior on the mirrored annotations, "shut-eye copies" on the
annotations and their copies with shut eyes (what the trainer does since the
shut-eye copies were added: src/landmarks/shape_prior.h). This is numpy's own
version of what `facetrack train --shape-prior NOISE` builds into a model; the
trained models' cross-validation (bench/landmarks/landmarks_cv_prior.txt) checks it.
"""
import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from landmarks_paired import EYES, nme, read_pts  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
# 68-point left/right partner of each point (as src/landmarks/shape.cpp's mirror_index).
MIRROR = [16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17,
          27, 28, 29, 30, 35, 34, 33, 32, 31, 45, 44, 43, 42, 47, 46, 39, 38, 37, 36, 41, 40,
          54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55, 64, 63, 62, 61, 60, 67, 66, 65]


def shut(shape, eyes):
    out = shape.copy()
    for eye in eyes:
        for upper, lower in EYES[eye][1]:
            out[upper] = out[lower] = shape[lower] + 0.25 * (shape[upper] - shape[lower])
    return out


def with_shut_eye_copies(shapes):
    """As the trainer: each shape, then both eyes shut, then one (left if odd)."""
    extra = []
    for i, s in enumerate(shapes):
        extra += [shut(s, ("left", "right")), shut(s, ("left",) if i % 2 else ("right",))]
    return shapes + extra


def similarity(src, dst):
    """Least-squares similarity src -> dst: (R, src centroid, dst centroid)."""
    ms, md = src.mean(0), dst.mean(0)
    s0, d0 = src - ms, dst - md
    n = (s0 ** 2).sum()
    a = (s0 * d0).sum() / n
    b = (s0[:, 0] * d0[:, 1] - s0[:, 1] * d0[:, 0]).sum() / n
    return np.array([[a, -b], [b, a]]), ms, md


class Prior:
    def __init__(self, shapes):
        mean = shapes[0] - shapes[0].mean(0)
        for _ in range(4):  # generalised Procrustes
            aligned = []
            for s in shapes:
                r, ms, md = similarity(s, mean)
                aligned.append((s - ms) @ r.T + md)
            mean = np.mean(aligned, 0)
        flat = np.array(aligned).reshape(len(shapes), -1)
        self.mean = mean
        self.mu = flat.mean(0)
        _, sv, self.modes = np.linalg.svd(flat - self.mu, full_matrices=False)
        self.var = sv ** 2 / len(shapes)
        self.iod = np.linalg.norm(mean[36] - mean[45])

    def apply(self, shape, noise=None, keep=None):
        r, ms, md = similarity(shape, self.mean)
        c = (((shape - ms) @ r.T + md).reshape(-1) - self.mu) @ self.modes.T
        if keep is not None:
            c[keep:] = 0
        else:
            c *= self.var / (self.var + (noise * self.iod) ** 2)
        pulled = (self.mu + c @ self.modes).reshape(-1, 2)
        return (pulled - md) @ np.linalg.inv(r).T + ms


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cv_dir")
    ap.add_argument("name")
    ap.add_argument("--train", default=str(ROOT.parent / "shared/data/faces300w/train"))
    args = ap.parse_args()
    names = sorted(p.stem for p in Path(args.train).glob("*.pts"))  # the trainer's order (bytes)
    fold = {n: i % 10 for i, n in enumerate(names)}
    truth = {n: read_pts(Path(args.train) / f"{n}.pts") for n in names}
    priors = {}

    def prior(j, extra):
        if (j, extra) not in priors:
            shapes = [truth[n] for n in names if fold[n] != j]
            if extra == "mirrored":
                shapes += [(s * np.array([-1.0, 1.0]))[MIRROR] for s in shapes]
            elif extra == "shut":
                shapes = with_shut_eye_copies(shapes)
            priors[(j, extra)] = Prior(shapes)
        return priors[(j, extra)]

    settings = [("noise %.3f" % v, dict(noise=v), None) for v in (0.01, 0.015, 0.02, 0.025, 0.03)]
    settings += [("modes %d" % k, dict(keep=k), None) for k in (40, 50, 60)]
    settings += [("noise 0.020, mirrored shapes", dict(noise=0.02), "mirrored")]
    settings += [("noise 0.020, shut-eye copies", dict(noise=0.02), "shut")]
    for view in ("m1", "m0"):
        pred_dir = Path(args.cv_dir) / f"pool_{args.name}_{view}"
        preds = sorted(pred_dir.glob("*.pts"))
        if not preds:
            sys.exit(f"bench/landmarks/landmarks_shape_prior.py: no predictions in {pred_dir}")
        shapes = [(p.stem, read_pts(p)) for p in preds]
        base = np.array([nme(s, truth[n]) for n, s in shapes])
        lfpw = np.array([n.startswith("lfpw") for n, _ in shapes])
        label = "with the mirrored view" if view == "m1" else "one cascade"
        print(f"# {pred_dir}: {len(base)} faces ({lfpw.sum()} LFPW), {label}, mean NME {100 * base.mean():.3f}%")
        for text, kw, extra in settings:
            after = np.array([nme(prior(fold[n], extra).apply(s, **kw), truth[n]) for n, s in shapes])
            d = 100 * (after - base)
            se = d.std(ddof=1) / np.sqrt(len(d))
            se_l = d[lfpw].std(ddof=1) / np.sqrt(lfpw.sum())
            print(f"  {text:30s} {100 * after.mean():.3f}%  pooled {d.mean():+.3f} +- {se:.3f}  "
                  f"LFPW {d[lfpw].mean():+.3f} +- {se_l:.3f} points")
    return 0


if __name__ == "__main__":
    sys.exit(main())
