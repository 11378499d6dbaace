#!/usr/bin/env python3
"""scripts/soak.py without running a soak: the same seed draws the same runs (worlds, variants,
fault files) and another seed others; the fault files hold one or two faults of known kinds
with ordered windows (the launch checks them fully: a soak run with a bad one is a crash);
a finished run is classified by the summary's rules (crash, hang, collision while localization
held, diverged, early stop); --n 0 is refused. Needs the workspace's setup.bash sourced
(generate_world through rosrun), no ROS master."""
import os
import subprocess
import sys
import tempfile
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import ee_runs  # noqa: E402
import soak  # noqa: E402


def finished(returncode, results):
    r = ee_runs.Run("x", {}, "/nonexistent")
    r.returncode = returncode
    r.results = results
    return r


def result(mean=0.05, mx=0.2, collisions=0, stop="no_candidates", coverage=1.0):
    return {"localization_error_m": {"mean": mean, "max": mx}, "collisions": collisions,
            "stop_reason": stop, "coverage": coverage}


class Draw(unittest.TestCase):
    def draw(self, seed, d):
        return [(r.name, sorted(r.args.items()), w) for r, w in soak.draw_runs(12, seed, d)]

    def test_same_seed_same_runs_other_seed_other_runs(self):
        with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
            first = self.draw(3, a)
            again = self.draw(3, a)
            other = self.draw(4, b)
            self.assertEqual(first, again)
            self.assertNotEqual([x[1] for x in first], [x[1] for x in other])
            faults = [dict(x[1]).get("faults") for x in first if "faults" in dict(x[1])]
            self.assertTrue(faults, "12 draws at p = 0.3 gave no fault file")
            kinds = {"kidnap", "beacon_blackout", "lidar_dropout", "odometry_bias", "beam_noise"}
            for path in faults:
                with open(path) as f:
                    entries = yaml.safe_load(f)["faults"]
                self.assertTrue(1 <= len(entries) <= 2, path)
                for e in entries:
                    self.assertIn(e["kind"], kinds)
                    if e["kind"] != "kidnap":
                        self.assertLessEqual(0.0, e["from_s"])
                        self.assertLess(e["from_s"], e["to_s"])


class Classify(unittest.TestCase):
    def test_rules(self):
        self.assertEqual(soak.classify(finished(0, result())), [])
        self.assertEqual(soak.classify(finished(1, None)), ["crash"])
        self.assertEqual(soak.classify(finished(-1, None)), ["hang"])
        self.assertEqual(soak.classify(finished(0, result(collisions=2))), ["collision_while_held"])
        self.assertEqual(soak.classify(finished(0, result(mean=0.3, mx=0.9, collisions=2))),
                         ["diverged"])  # a collision of a lost filter is the divergence's
        self.assertEqual(soak.classify(finished(0, result(coverage=0.5))), ["early_stop"])
        self.assertEqual(soak.classify(finished(0, result(stop="max_sim_time", coverage=0.5))), [])

    def test_n_below_one_is_refused(self):
        p = subprocess.run(["/usr/bin/python3", soak.__file__, "--n", "0"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--n must be >= 1", p.stderr.decode())


if __name__ == "__main__":
    import rosunit
    # --gtest_output=xml:PATH (from CMakeLists.txt) names the result file.
    rosunit.unitrun("entropy_explorer", "soak", "__main__")
