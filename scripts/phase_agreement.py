#!/usr/bin/env python3
"""Phase agreement of two pointing-eval runs (issue 4's frame-rate figure).

    scripts/phase_agreement.py A/trace.csv B/trace.csv

Pairs the frames of the two trace.csv files by (subject, take, time rounded to 1 ms), so a
10 frames/s run pairs with every third frame of a 30 frames/s run, and prints one JSON line:
the fraction of paired frames with the same phase, the paired frame count, and the fraction
whose three log-likelihoods are identical. Exit code 2 on a missing or malformed file.
"""
import csv
import json
import sys


def load(path):
    rows = {}
    try:
        with open(path, newline="") as f:
            for line, r in enumerate(csv.DictReader(f), start=2):
                try:
                    key = (r["subject"], r["take"], round(float(r["time_s"]) * 1000))
                    rows[key] = (r["phase"], r["ll_non_gesture"], r["ll_move_to"], r["ll_point_to"])
                except (KeyError, TypeError, ValueError) as e:
                    sys.exit(f"phase_agreement: {path}:{line}: expected a trace.csv row ({e})")
    except OSError as e:
        sys.exit(f"phase_agreement: {path}: {e.strerror}")
    return rows


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    a, b = load(sys.argv[1]), load(sys.argv[2])
    pairs = [(a[k], b[k]) for k in a if k in b]
    if not pairs:
        print("phase_agreement: the two traces share no frame", file=sys.stderr)
        return 2
    same = sum(x[0] == y[0] for x, y in pairs)
    same_ll = sum(x[1:] == y[1:] for x, y in pairs)
    print(json.dumps({"agreement": same / len(pairs), "frames": len(pairs),
                      "identical_log_likelihoods": same_ll / len(pairs)}))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except SystemExit as e:
        if isinstance(e.code, str):
            print(e.code, file=sys.stderr)
            sys.exit(2)
        raise
