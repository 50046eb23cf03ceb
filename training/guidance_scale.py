#!/usr/bin/env python3
"""Can the scale of a robot-guidance gesture be told from the body? (docs/direction.md, issue 6)

Per guidance gesture (labelled point_to frames of `robot_guidance`, medians over its frames):
seven posture features of the pointing arm, and the floor point error of the head-, shoulder- and
elbow-hand lines. A logistic regression (small = 1) is fitted on the true joints (tracks_gt.csv)
of track-level corpora (`pointing-sim --joints` is not needed: tracks_gt.csv has the joints),
optionally with tracker-like joint noise, and scored on other takes: the rank AUC, and how many
gestures meet 0.5 m when the classifier switches from the head-hand line to the shoulder-hand
line.

  guidance_scale.py --train C5 C6 --test-truth R2 [--test-tracker R2:RUN/seed_1 ...]
                    [--noise-elbow-m 0.05 --noise-shoulder-m 0.04] [--sample TAKE[:TRACKS]]

Writes one JSON object per scored set on stdout; logs on stderr. numpy only.
"""
import argparse
import collections
import csv
import glob
import json
import os
import re
import sys

import numpy as np

FEATURES = ["arm_from_hanging_deg", "upper_arm_from_hanging_deg", "bend_deg", "extension",
            "hand_below_head", "hand_ahead_of_head", "hand_below_shoulder"]
LINES = ["head_hand", "shoulder_hand", "elbow_hand"]


def load(path):
    with open(path) as f:
        return {int(r["frame"]): r for r in csv.DictReader(f)}


def point(row, key):
    try:
        return np.array([float(row[key + "_" + a]) for a in "xyz"])
    except (KeyError, ValueError):
        return None


def angle_deg(a, b):
    c = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def read_floor(root):
    """The floor plane (point, unit normal; camera frame) from DATASET/scene.yml's `floor:` line."""
    path = os.path.join(root, "scene.yml")
    with open(path) as f:
        for line in f:
            m = re.match(r"\s*floor:\s*\{point:\s*\[([^]]*)\],\s*normal:\s*\[([^]]*)\]\}", line)
            if m:
                p0 = np.array([float(v) for v in m.group(1).split(",")])
                n = np.array([float(v) for v in m.group(2).split(",")])
                return p0, n / np.linalg.norm(n)
    sys.exit(f"guidance_scale.py: {path}: no line `floor: {{point: [x, y, z], normal: [x, y, z]}}`")


def floor_point(origin, through, floor):
    """Where the ray origin -> through meets the floor, or None when it does not go down."""
    p0, n = floor
    d = through - origin
    if np.dot(d, -n) <= 1e-6:
        return None
    return origin + np.dot(n, p0 - origin) / np.dot(n, d) * d


def gestures(rows, labels, floor):
    """(small, features, floor errors, gesture id) per guidance gesture with usable frames."""
    down = -floor[1]
    by_gesture = collections.defaultdict(list)
    for r in labels:
        if r["task"] == "robot_guidance" and r["phase"] == "point_to":
            by_gesture[r["gesture"]].append(r)
    out = []
    for gid, frames in by_gesture.items():
        side = frames[0]["hand"]
        target = np.array([float(frames[0]["target_" + a]) for a in "xyz"])
        feats, errs = [], []
        for r in frames:
            t = rows.get(int(r["frame"]))
            if t is None:
                continue
            s, e, h, head = (point(t, side + "_shoulder"), point(t, side + "_elbow"),
                             point(t, side + "_hand"), point(t, "head"))
            if s is None or e is None or h is None or head is None:
                continue
            arm = np.linalg.norm(e - s) + np.linalg.norm(h - e)
            feats.append([angle_deg(h - s, down), angle_deg(e - s, down), angle_deg(e - s, h - e),
                          np.linalg.norm(h - s) / arm, (h - head)[1] / arm,
                          np.linalg.norm((h - head)[[0, 2]]) / arm, (h - s)[1] / arm])
            pts = [floor_point(o, h, floor) for o in (head, s, e)]
            errs.append([np.linalg.norm(p - target) if p is not None else np.inf for p in pts])
        if feats:
            out.append((frames[0]["scale"] == "small", np.median(feats, axis=0),
                        np.median(errs, axis=0), gid))
    return out


def takes(root):
    return sorted(d for d in glob.glob(os.path.join(root, "s*", "*"))
                  if os.path.isfile(os.path.join(d, "labels.csv")))


def labels_of(take):
    with open(os.path.join(take, "labels.csv")) as f:
        return list(csv.DictReader(f))


def with_noise(rows, rng, elbow_m, shoulder_m):
    """Joint noise like the tracker's: a fixed offset per take plus half as much per frame."""
    sd = {"left_elbow": elbow_m, "right_elbow": elbow_m,
          "left_shoulder": shoulder_m, "right_shoulder": shoulder_m}
    offset = {k: rng.normal(0.0, s, 3) for k, s in sd.items()}
    out = {}
    for f, r in rows.items():
        r = dict(r)
        for k, s in sd.items():
            p = point(r, k)
            if p is None:
                continue
            p = p + offset[k] + rng.normal(0.0, s / 2, 3)
            for i, a in enumerate("xyz"):
                r[k + "_" + a] = repr(float(p[i]))
        out[f] = r
    return out


def auc(score, positive):
    """Rank AUC (Mann-Whitney U / (n1 n0)); ties get no special care (continuous scores)."""
    positive = np.asarray(positive, bool)
    ranks = np.argsort(np.argsort(score))
    n1, n0 = positive.sum(), (~positive).sum()
    if n1 == 0 or n0 == 0:
        return None
    return float((ranks[positive].sum() - n1 * (n1 - 1) / 2) / (n1 * n0))


def fit_logistic(x, y, iterations=5000, step=0.1, ridge=1e-3):
    """Logistic regression on standardised features by gradient descent; returns the logit."""
    mu, sd = x.mean(0), x.std(0)
    sd[sd == 0] = 1.0
    a = np.c_[np.ones(len(x)), (x - mu) / sd]
    w = np.zeros(a.shape[1])
    for _ in range(iterations):
        p = 1.0 / (1.0 + np.exp(-a @ w))
        w -= step * (a.T @ (p - y) / len(x) + ridge * w)
    return lambda z: np.c_[np.ones(len(z)), (z - mu) / sd] @ w


def score_set(name, gs, logit, thresholds):
    small = np.array([g[0] for g in gs])
    err = np.array([g[2] for g in gs])
    ok = err <= 0.5
    s = logit(np.array([g[1] for g in gs]))
    report = {"set": name, "gestures": len(gs), "small": int(small.sum()), "auc": auc(s, small),
              "within_0_5_m": {line: int(ok[:, i].sum()) for i, line in enumerate(LINES)},
              "oracle_scale_head_or_shoulder": int(np.where(small, ok[:, 1], ok[:, 0]).sum()),
              "switch": []}
    for th in thresholds:
        pick = s > th
        report["switch"].append({"logit_above": th, "within_0_5_m": int(
            np.where(pick, ok[:, 1], ok[:, 0]).sum()), "small_switched": int((pick & small).sum()),
            "large_switched": int((pick & ~small).sum())})
    return report


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--train", nargs="+", required=True, help="track-level datasets (tracks_gt.csv)")
    ap.add_argument("--test-truth", nargs="*", default=[], help="datasets scored on their true joints")
    ap.add_argument("--test-tracker", nargs="*", default=[],
                    help="DATA:RUN pairs: labels from DATA, tracks.csv from RUN/<subject>/<take>")
    ap.add_argument("--noise-elbow-m", type=float, default=0.0)
    ap.add_argument("--noise-shoulder-m", type=float, default=0.0)
    ap.add_argument("--draws", type=int, default=5, help="noisy copies of each training take")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--thresholds", type=float, nargs="*", default=[-1.5, -1.0, 0.0])
    ap.add_argument("--sample", nargs="*", default=[],
                    help="TAKE or TAKE:TRACKS (default tracks: the take's tracks_gt.csv)")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    noisy = args.noise_elbow_m > 0 or args.noise_shoulder_m > 0
    x, y = [], []
    for root in args.train:
        found = takes(root)
        if not found:
            sys.exit(f"guidance_scale.py: no take with labels.csv under {root}")
        floor = read_floor(root)
        for take in found:
            rows, labels = load(os.path.join(take, "tracks_gt.csv")), labels_of(take)
            for _ in range(args.draws if noisy else 1):
                r = with_noise(rows, rng, args.noise_elbow_m, args.noise_shoulder_m) if noisy else rows
                for g in gestures(r, labels, floor):
                    x.append(g[1])
                    y.append(float(g[0]))
    print(f"guidance_scale.py: {len(y)} training gestures ({int(sum(y))} small)", file=sys.stderr)
    logit = fit_logistic(np.array(x), np.array(y))
    for root in args.test_truth:
        floor = read_floor(root)
        gs = [g for t in takes(root)
              for g in gestures(load(os.path.join(t, "tracks_gt.csv")), labels_of(t), floor)]
        print(json.dumps(score_set(root + " (true joints)", gs, logit, args.thresholds)))
    for pair in args.test_tracker:
        data, run = pair.split(":", 1)
        floor = read_floor(data)
        gs = []
        for t in takes(data):
            rel = os.path.relpath(t, data)
            tracks = os.path.join(run, rel, "tracks.csv")
            if not os.path.isfile(tracks):
                sys.exit(f"guidance_scale.py: {tracks} missing")
            gs += gestures(load(tracks), labels_of(t), floor)
        print(json.dumps(score_set(run + " (tracker)", gs, logit, args.thresholds)))
    for spec in args.sample:
        take, _, tracks = spec.partition(":")
        rows = load(tracks or os.path.join(take, "tracks_gt.csv"))
        floor = read_floor(os.path.dirname(os.path.dirname(os.path.abspath(take))))
        for small, f, err, gid in gestures(rows, labels_of(take), floor):
            print(json.dumps({"take": take, "tracks": tracks or "tracks_gt.csv", "gesture": gid,
                              "small": bool(small), "logit": float(logit(f[None])[0]),
                              "features": dict(zip(FEATURES, map(float, f))),
                              "floor_error_m": dict(zip(LINES, map(float, err)))}))


if __name__ == "__main__":
    main()
