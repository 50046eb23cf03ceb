#!/usr/bin/env python3
"""The Markdown table of evaluate-rendered.sh: one row per direction estimator.

    rendered_table.py OUT_DIR [OUT_DIR...] -- ESTIMATOR...

Each OUT_DIR holds one run's frames.json (frame scores, all estimators) and gestures_<E>.json
(gesture scores of estimator E), as pointing-recognize --evaluate writes them. With one OUT_DIR
the figures are that run's; with several (one per tracker seed) each figure is the mean over the
runs followed by its range [min-max], and counts of wrong and spurious selections and of spurious
events are summed. The last column counts events no labelled gesture of their task explains:
guidance events outside robot-guidance gestures, and target_selected events outside every gesture.
When every OUT_DIR also holds the robot's <subject>/<take>/events.jsonl, a last line scores its
`phase` events against labels.csv (phase_events.py).
"""
import glob
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import phase_events  # noqa: E402


def load(out, names):
    frames = json.load(open(f"{out}/frames.json"))
    gestures = {n: json.load(open(f"{out}/gestures_{n}.json"))["gestures"] for n in names}
    return frames, gestures


def cell(values, fmt, spread):
    """values: one per run (None = no samples in that run)."""
    known = [v for v in values if v is not None]
    if not known:
        return "-"
    if not spread:
        return fmt.format(known[0])
    mean = fmt.format(sum(known) / len(known))
    missing = "" if len(known) == len(values) else f", {len(values) - len(known)} without"
    return f"{mean} [{fmt.format(min(known))}-{fmt.format(max(known))}{missing}]"


def main(argv):
    if "--" not in argv:
        sys.exit("usage: rendered_table.py OUT_DIR [OUT_DIR...] -- ESTIMATOR...")
    split = argv.index("--")
    outs, names = argv[:split], argv[split + 1:]
    if not outs or not names:
        sys.exit("usage: rendered_table.py OUT_DIR [OUT_DIR...] -- ESTIMATOR...")
    runs = [load(o, names) for o in outs]
    spread = len(runs) > 1
    first = runs[0][0]
    print(f"{first['takes']} takes, {first['frames']} frames, phases from the {first['provider']}"
          + (f", mean [range] over {len(runs)} tracker seeds (wrong and spurious selections and spurious events summed)"
             if spread else "") + "\n")
    print("| estimator | TSR (frames) | guidance error, m (mean / median, n) | cursor error, cm (mean, n) "
          "| direction error large / small, deg | selections right / wrong / spurious (gestures) "
          "| guidance <= 0.5 m (gestures) | cursor on the screen (gestures) "
          "| spurious guidance / selections outside gestures (events) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in names:
        s = [r[0]["estimators"][name] for r in runs]
        g = [r[1][name] for r in runs]
        ge = [x["guidance_error_m"] for x in s]
        ce = [x["cursor_error_cm"] for x in s]
        de = [x["direction_error_deg"] for x in s]

        def c(values, fmt):
            return cell(values, fmt, spread)

        print(f"| `{name}` | {c([x['target_selection_rate'] for x in s], '{:.3f}')} ({s[0]['target_frames']}) "
              f"| {c([x['mean'] for x in ge], '{:.2f}')} / {c([x['median'] for x in ge], '{:.2f}')}, "
              f"{c([x['n'] for x in ge], '{:.0f}')} "
              f"| {c([x['mean'] for x in ce], '{:.1f}')}, {c([x['n'] for x in ce], '{:.0f}')} "
              f"| {c([x.get('large', {}).get('mean') for x in de], '{:.1f}')} / "
              f"{c([x.get('small', {}).get('mean') for x in de], '{:.1f}')} "
              f"| {c([x['selection_correct_rate'] for x in g], '{:.2f}')} of {g[0]['selection_gestures']} / "
              f"{sum(x['selection_wrong'] for x in g)} / {sum(x['spurious_selections'] for x in g)} "
              f"| {c([x['guidance_ok_rate'] for x in g], '{:.2f}')} of {g[0]['guidance_gestures']} "
              f"| {c([x['cursor_ok_rate'] for x in g], '{:.2f}')} of {g[0]['cursor_gestures']} "
              f"| {sum(x.get('spurious_guidance', 0) for x in g)} / "
              f"{sum(x.get('selections_outside_gestures', 0) for x in g)} |")
    if all(glob.glob(os.path.join(o, "*", "*", "events.jsonl")) for o in outs):
        try:
            p = [phase_events.summary(o) for o in outs]
        except phase_events.BadInput as e:
            sys.exit(f"rendered_table.py: {e}")
        recall = ", ".join(
            f"{name} {cell([x['recall'][name] for x in p], '{:.3f}', spread)}"
            for name in phase_events.PHASES)
        print(f"\nPhases (the robot's `phase` events, each held until the next, against labels.csv): "
              f"right on {cell([x['prr'] for x in p], '{:.3f}', spread)} of {p[0]['frames']} "
              f"frames; recall {recall}.")


if __name__ == "__main__":
    main(sys.argv[1:])
