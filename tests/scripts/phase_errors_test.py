#!/usr/bin/env python3
"""scripts/phase_errors.py on a hand-made trace whose decisions come one frame late.

    phase_errors_test.py PATH/TO/phase_errors.py
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = sys.argv.pop(1) if len(sys.argv) > 1 else "scripts/phase_errors.py"

# One take: 5 non_gesture, 3 move_to, 6 point_to, 6 non_gesture frames; every decision is the
# previous frame's truth, so each segment's first frame is wrong and nothing else.
TRUTH = ["non_gesture"] * 5 + ["move_to"] * 3 + ["point_to"] * 6 + ["non_gesture"] * 6
DECIDED = TRUTH[:1] + TRUTH[:-1]


def write_trace(directory, truth, decided):
    path = os.path.join(directory, "trace.csv")
    with open(path, "w") as f:
        f.write("subject,take,session,frame,time_s,truth,phase,carried\n")
        for i, (t, d) in enumerate(zip(truth, decided)):
            f.write(f"s01,cascade_01,cascade,{i},{i / 10},{t},{d},0\n")
    return path


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


class PhaseErrors(unittest.TestCase):
    def test_late_decisions_land_on_each_segments_first_frame(self):
        with tempfile.TemporaryDirectory() as d:
            result = run(write_trace(d, TRUTH, DECIDED))
            self.assertEqual(result.returncode, 0, result.stderr)
            out = json.loads(result.stdout)
        self.assertEqual(out["frames"], 20)
        self.assertEqual(out["errors"], 3)
        self.assertAlmostEqual(out["prr"], 17 / 20)
        buckets = {(b["truth"], b["position"], b["decided"]): (b["frames"], b["of"])
                   for b in out["buckets"]}
        self.assertEqual(buckets, {
            ("move_to", "start+0", "non_gesture"): (1, 1),
            ("point_to", "start+0", "move_to"): (1, 1),
            ("non_gesture", "after_point_to+0", "point_to"): (1, 1),
        })

    def test_an_unknown_phase_is_one_line_and_exit_two(self):
        with tempfile.TemporaryDirectory() as d:
            result = run(write_trace(d, TRUTH, DECIDED[:-1] + ["pointing"]))
        self.assertEqual(result.returncode, 2)
        self.assertIn("trace.csv:21: phase 'pointing'", result.stderr)
        self.assertEqual(result.stderr.count("\n"), 1)


if __name__ == "__main__":
    unittest.main()
