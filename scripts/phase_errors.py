#!/usr/bin/env python3
"""Where the phase errors of a pointing-eval run lie (docs/results.md, tenth session).

    scripts/phase_errors.py R/trace.csv [--data DATASET] [--table] [--top N]

Splits every frame of trace.csv by its place in the labelled segments of its take:
- non_gesture frames: `after_point_to+k` (the first 6 frames after a point_to, k = 0..5),
  `before_move_to-k` (the last 3 before a move_to), else `idle`;
- move_to and point_to frames: `start+k` and `end-k` (the first and last 3), else `mid`;
and counts the frames decided otherwise. With --data (the dataset pointing-eval read) the
move_to and point_to frames are also split by the gesture's scale and, for marker sessions, by
the marker's vertical angle (the `_vNNN` of its target id; cascade takes: `cascade`).

Prints one JSON object on stdout (--table: Markdown tables instead). Exit code 2 on a missing or
malformed file.
"""
import argparse
import collections
import csv
import json
import os
import re
import sys

PHASES = ("non_gesture", "move_to", "point_to")


def fail(message):
    print(f"phase_errors: {message}", file=sys.stderr)
    sys.exit(2)


def read_csv(path, needed):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in needed if c not in (reader.fieldnames or [])]
            if missing:
                fail(f"{path}: missing column(s) {', '.join(missing)}")
            rows = list(reader)
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    for line, r in enumerate(rows, start=2):
        for c in ("truth", "phase"):
            if c in needed and r[c] not in PHASES:
                fail(f"{path}:{line}: {c} '{r[c]}' is not one of {', '.join(PHASES)}")
    return rows


def position(truth, previous, following, from_start, from_end):
    if truth == "non_gesture":
        if previous == "point_to" and from_start < 6:
            return f"after_point_to+{from_start}"
        if following == "move_to" and from_end < 3:
            return f"before_move_to-{from_end}"
        return "idle"
    if from_start < 3:
        return f"start+{from_start}"
    if from_end < 3:
        return f"end-{from_end}"
    return "mid"


def gesture_groups(data, subject, take):
    """frame -> (scale, vertical angle) of the take's gesture frames, from its labels.csv."""
    path = os.path.join(data, subject, take, "labels.csv")
    rows = read_csv(path, ("frame", "phase", "target", "scale", "gesture"))
    target_of = {}
    for r in rows:
        if r["gesture"] and r["gesture"] not in target_of:
            target_of[r["gesture"]] = r["target"]
    groups = {}
    for line, r in enumerate(rows, start=2):
        if r["phase"] == "non_gesture":
            continue
        m = re.search(r"_v(\d+)", target_of.get(r["gesture"], ""))
        angle = m.group(1) if m else ("cascade" if take.startswith("cascade") else "-")
        try:
            groups[int(r["frame"])] = (r["scale"], angle)
        except ValueError:
            fail(f"{path}:{line}: frame '{r['frame']}' is not an integer")
    return groups


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("trace", help="pointing-eval's trace.csv")
    parser.add_argument("--data", help="the dataset folder, for the per-scale and per-angle split")
    parser.add_argument("--table", action="store_true", help="Markdown tables instead of JSON")
    parser.add_argument("--top", type=int, default=20, help="buckets listed, most errors first")
    args = parser.parse_args()

    rows = read_csv(args.trace, ("subject", "take", "frame", "truth", "phase"))
    takes = collections.defaultdict(list)
    for line, r in enumerate(rows, start=2):
        try:
            r["frame"] = int(r["frame"])
        except ValueError:
            fail(f"{args.trace}:{line}: frame '{r['frame']}' is not an integer")
        takes[(r["subject"], r["take"])].append(r)

    totals, errors = collections.Counter(), collections.Counter()
    group_totals, group_errors = collections.Counter(), collections.Counter()
    frames = wrong = 0
    for (subject, take), rs in sorted(takes.items()):
        rs.sort(key=lambda r: r["frame"])
        groups = gesture_groups(args.data, subject, take) if args.data else {}
        segments, start = [], 0
        for i in range(1, len(rs) + 1):
            if i == len(rs) or rs[i]["truth"] != rs[start]["truth"]:
                segments.append((start, i))
                start = i
        for j, (a, b) in enumerate(segments):
            truth = rs[a]["truth"]
            previous = rs[segments[j - 1][0]]["truth"] if j > 0 else None
            following = rs[segments[j + 1][0]]["truth"] if j + 1 < len(segments) else None
            for i in range(a, b):
                where = position(truth, previous, following, i - a, b - 1 - i)
                decided = rs[i]["phase"]
                frames += 1
                totals[(truth, where)] += 1
                if decided != truth:
                    wrong += 1
                    errors[(truth, where, decided)] += 1
                group = groups.get(rs[i]["frame"])
                if group:
                    group_totals[(truth,) + group] += 1
                    group_errors[(truth,) + group] += decided != truth

    if frames == 0:
        fail(f"{args.trace}: no frames")
    buckets = [
        {"truth": t, "position": w, "decided": d, "frames": n, "of": totals[(t, w)]}
        for (t, w, d), n in sorted(errors.items(), key=lambda kv: (-kv[1], kv[0]))[: args.top]
    ]
    by_group = [
        {"truth": t, "scale": s, "angle": a, "frames": n, "wrong": group_errors[(t, s, a)]}
        for (t, s, a), n in sorted(group_totals.items())
    ]
    if not args.table:
        out = {"frames": frames, "errors": wrong, "prr": 1 - wrong / frames, "buckets": buckets}
        if args.data:
            out["by_scale_and_angle"] = by_group
        print(json.dumps(out))
        return
    print(f"{frames} frames, {wrong} errors, PRR {100 * (1 - wrong / frames):.2f} %\n")
    print("| truth | position | decided | frames | of the position's | share of all frames |")
    print("|---|---|---|---|---|---|")
    for b in buckets:
        print(f"| {b['truth']} | {b['position']} | {b['decided']} | {b['frames']} | {b['of']} "
              f"| {100 * b['frames'] / frames:.1f} % |")
    if args.data:
        print("\n| truth | scale | angle | frames | recognised |")
        print("|---|---|---|---|---|")
        for g in by_group:
            print(f"| {g['truth']} | {g['scale']} | {g['angle']} | {g['frames']} "
                  f"| {100 * (1 - g['wrong'] / g['frames']):.1f} % |")


if __name__ == "__main__":
    main()
