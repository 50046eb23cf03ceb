#!/usr/bin/env python3
"""src/pipeline/tools/phase_events.py on a hand-made evaluate-rendered.sh folder of two takes.

    phase_events_test.py PATH/TO/phase_events.py
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = sys.argv.pop(1) if len(sys.argv) > 1 else "src/pipeline/tools/phase_events.py"


def write_take(root, name, labels, events):
    """labels: [(frame, phase)]; events: JSON objects, one per line of events.jsonl."""
    take = os.path.join(root, "s01", name)
    os.makedirs(take)
    with open(os.path.join(take, "labels.csv"), "w") as f:
        f.write("frame,phase,task,target,target_x,target_y,target_z,hand,scale,gesture\n")
        for frame, phase in labels:
            f.write(f"{frame},{phase},none,,,,,none,none,\n")
    with open(os.path.join(take, "events.jsonl"), "w") as f:
        for e in events:
            f.write(json.dumps(e) + "\n")


def phase(frame, name):
    return {"type": "phase", "frame": frame, "time_s": frame / 10, "phase": name}


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


class PhaseEvents(unittest.TestCase):
    def test_each_event_holds_until_the_next(self):
        with tempfile.TemporaryDirectory() as d:
            # Take 1: the move_to is decided a frame late, the return to non_gesture a frame late.
            truth = ["non_gesture"] * 3 + ["move_to"] * 2 + ["point_to"] * 3 + ["non_gesture"] * 2
            write_take(d, "take01", list(enumerate(truth)),
                       [phase(4, "move_to"), phase(5, "point_to"),
                        {"type": "cursor", "frame": 6, "time_s": 0.6}, phase(9, "non_gesture")])
            # Take 2: frame 2 is not labelled, but its point_to event holds on frames 3 and 4.
            write_take(d, "take02", [(0, "non_gesture"), (1, "non_gesture"), (3, "non_gesture"),
                                     (4, "non_gesture")], [phase(2, "point_to")])
            result = run(d)
        self.assertEqual(result.returncode, 0, result.stderr)
        out = json.loads(result.stdout)
        self.assertEqual(out["frames"], 14)
        self.assertAlmostEqual(out["prr"], 10 / 14)  # take 1: 8 of 10, take 2: 2 of 4
        self.assertAlmostEqual(out["recall"]["non_gesture"], 6 / 9)
        self.assertAlmostEqual(out["recall"]["move_to"], 1 / 2)
        self.assertAlmostEqual(out["recall"]["point_to"], 1.0)

    def test_an_unknown_phase_is_one_line_and_exit_two(self):
        with tempfile.TemporaryDirectory() as d:
            write_take(d, "take01", [(0, "non_gesture"), (1, "point_to")],
                       [phase(1, "point_to"), phase(2, "pointing")])
            result = run(d)
        self.assertEqual(result.returncode, 2)
        self.assertIn("events.jsonl:2: phase 'pointing'", result.stderr)
        self.assertEqual(result.stderr.count("\n"), 1)

    def test_frames_out_of_order_are_refused(self):
        with tempfile.TemporaryDirectory() as d:
            write_take(d, "take01", [(1, "non_gesture"), (0, "non_gesture")], [])
            result = run(d)
        self.assertEqual(result.returncode, 2)
        self.assertIn("labels.csv:3: frame 0 after frame 1", result.stderr)


if __name__ == "__main__":
    unittest.main()
