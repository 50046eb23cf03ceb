#!/usr/bin/env python3
"""The phase a robot run reported, frame by frame, against the labels: evaluate-rendered.sh's
phase figures.

    phase_events.py OUT_DIR [OUT_DIR...]

Each OUT_DIR holds <subject>/<take>/{events.jsonl,labels.csv}, as evaluate-rendered.sh writes
them. A `phase` event holds from its frame until the next one; before the first, the phase is
non_gesture (the recognizer starts there, docs/events.md). Prints one JSON object per OUT_DIR
(one line each): `frames` (labelled frames), `prr` (the fraction whose held phase is the label)
and `recall` (per labelled phase, the fraction of its frames held in that phase; null when the
labels have none). Bad input (an unknown phase, a malformed event line): one line naming the
file and line on stderr, exit code 2.
"""
import csv
import glob
import json
import os
import sys

PHASES = ("non_gesture", "move_to", "point_to")


class BadInput(Exception):
    pass


def held_phases(events_path):
    """frame -> phase of every `phase` event in events.jsonl."""
    changes = {}
    with open(events_path) as f:
        for number, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                event = json.loads(line)
                if event.get("type") != "phase":
                    continue
                frame, phase = int(event["frame"]), event["phase"]
            except (ValueError, KeyError, TypeError) as e:
                raise BadInput(f"{events_path}:{number}: not a phase event line ({e})")
            if phase not in PHASES:
                raise BadInput(f"{events_path}:{number}: phase '{phase}' (expected one of "
                               f"{', '.join(PHASES)})")
            changes[frame] = phase
    return changes


def score(out):
    """Counts [truth][held] over every take of one OUT_DIR."""
    counts = {t: {h: 0 for h in PHASES} for t in PHASES}
    takes = sorted(glob.glob(os.path.join(out, "*", "*", "events.jsonl")))
    if not takes:
        raise BadInput(f"{out}: no <subject>/<take>/events.jsonl")
    for events_path in takes:
        changes = held_phases(events_path)
        labels_path = os.path.join(os.path.dirname(events_path), "labels.csv")
        with open(labels_path, newline="") as f:
            rows = list(csv.DictReader(f))
        order = sorted(changes)
        held, next_change, last_frame = "non_gesture", 0, None
        for number, row in enumerate(rows, 2):
            try:
                frame, truth = int(row["frame"]), row["phase"]
            except (KeyError, TypeError, ValueError) as e:
                raise BadInput(f"{labels_path}:{number}: no frame and phase ({e!r})")
            if last_frame is not None and frame <= last_frame:
                raise BadInput(f"{labels_path}:{number}: frame {frame} after frame {last_frame} "
                               "(expected increasing frames)")
            last_frame = frame
            if truth not in PHASES:
                raise BadInput(f"{labels_path}:{number}: phase '{truth}' (expected one of "
                               f"{', '.join(PHASES)})")
            # The last event at or before this frame holds (labels.csv is in frame order).
            while next_change < len(order) and order[next_change] <= frame:
                held = changes[order[next_change]]
                next_change += 1
            counts[truth][held] += 1
    return counts


def summary(out):
    counts = score(out)
    frames = sum(sum(row.values()) for row in counts.values())
    right = sum(counts[p][p] for p in PHASES)
    recall = {p: (counts[p][p] / sum(counts[p].values()) if sum(counts[p].values()) else None)
              for p in PHASES}
    return {"dir": out, "frames": frames, "prr": right / frames if frames else None,
            "recall": recall}


def main(argv):
    if not argv:
        print("usage: phase_events.py OUT_DIR [OUT_DIR...]", file=sys.stderr)
        return 2
    try:
        results = [summary(out) for out in argv]
    except (BadInput, OSError, KeyError, ValueError) as e:
        print(f"phase_events.py: {e}", file=sys.stderr)
        return 2
    for r in results:
        print(json.dumps(r))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
