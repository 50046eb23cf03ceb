#!/usr/bin/env python3
"""training/guidance_scale.py: known answers for its AUC and floor point, and on two simulator
corpora (pointing-sim, true joints) the scale of guidance gestures is told apart (AUC > 0.9).

    guidance_scale_test.py PATH/TO/guidance_scale.py PATH/TO/pointing-sim
"""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

SCRIPT, SIM = sys.argv.pop(1), sys.argv.pop(1)
spec = importlib.util.spec_from_file_location("guidance_scale", SCRIPT)
gs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(gs)


class GuidanceScale(unittest.TestCase):
    def test_auc_known_answers(self):
        # Scores 1..4 with positives at 2 and 4: of the 4 (positive, negative) pairs, 3 are in
        # order (2 > 1, 4 > 1, 4 > 3), so U / (n1 n0) = 0.75 (Mann-Whitney by hand).
        self.assertAlmostEqual(gs.auc(np.array([1.0, 2, 3, 4]), [0, 1, 0, 1]), 0.75)
        self.assertAlmostEqual(gs.auc(np.array([1.0, 2, 3, 4]), [0, 0, 1, 1]), 1.0)
        self.assertAlmostEqual(gs.auc(np.array([4.0, 3, 2, 1]), [0, 0, 1, 1]), 0.0)
        self.assertIsNone(gs.auc(np.array([1.0, 2]), [1, 1]))

    def test_floor_point(self):
        floor = (np.array([0.0, 1.3, 0.0]), np.array([0.0, -1.0, 0.0]))
        p = gs.floor_point(np.zeros(3), np.array([0.0, 1.0, 1.0]), floor)
        np.testing.assert_allclose(p, [0.0, 1.3, 1.3])
        self.assertIsNone(gs.floor_point(np.zeros(3), np.array([0.0, -1.0, 1.0]), floor))

    def test_scales_apart_on_true_joints(self):
        with tempfile.TemporaryDirectory(prefix="pointing_guidance_scale_") as d:
            for seed in (5, 6):
                subprocess.run([SIM, "--subjects", "12", "--seed", str(seed), "--fps", "10",
                                "--no-markers", "--takes", "2", "--out", f"{d}/c{seed}"],
                               check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            out = subprocess.run([sys.executable, SCRIPT, "--train", f"{d}/c5", "--test-truth",
                                  f"{d}/c6"], check=True, capture_output=True, text=True).stdout
            report = json.loads(out.splitlines()[0])
            self.assertGreater(report["gestures"], 30)
            self.assertGreater(report["small"], 5)
            self.assertGreater(report["auc"], 0.9)


if __name__ == "__main__":
    unittest.main()
