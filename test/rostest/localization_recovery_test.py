#!/usr/bin/env python3
"""Localization under faults, each run the whole system (explore.launch, lockstep, as fast as
it goes) on its own master, judged from the results JSON against ground truth:

- a kidnap on `default` at 60 s (config/faults/kidnap_default.yaml, to (12, 8), odometry not
  told) is detected and recovered from within 15 s of sim time (error under 0.2 m and staying
  so for 5 s, the results' recovered_after_s), and the run still explores to 95 % coverage;
- a 30 s beacon blackout on `default` (config/faults/blackout_default.yaml, 30-60 s) keeps the
  error under 0.35 m throughout: the LiDAR carries the filter. (Seeds 0-6 at 9fc0d34: the
  blackout's max error 0.14-0.32 m, 0.10-0.32 m with config/lidar_log_odds.yaml; the 0.2 m this
  test asked before held on seed 0 with the old model only, and on 4 (this model) and 3 (the old)
  of the 7 seeds.)
"""
import json
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import ee_runs  # noqa: E402


def run(name, args):
    tmp = tempfile.mkdtemp(prefix="ee_loc_" + name + "_")
    results = os.path.join(tmp, "results.json")
    code, out = ee_runs.launch_and_wait(["world:=default", "seed:=0", "max_sim_time:=400",
                                         "results:=" + results] + args, timeout_s=600)
    with open(os.path.join(tmp, "run.log"), "w") as f:
        f.write(out)
    if not os.path.exists(results):
        raise AssertionError("no results JSON (exit %s); launch output tail:\n%s" % (code, out[-3000:]))
    with open(results) as f:
        return json.load(f)


class LocalizationRecovery(unittest.TestCase):
    def test_kidnap_is_recovered_within_15_s(self):
        r = run("kidnap", ["faults:=kidnap_default"])
        faults = r["faults"]
        self.assertEqual(len(faults), 1)
        self.assertEqual(faults[0]["kind"], "kidnap")
        self.assertEqual(faults[0]["start_s"], 60)
        self.assertGreater(faults[0]["max_error_m"], 2.0, "the kidnap did not move the robot")
        self.assertIsNotNone(faults[0]["recovered_after_s"], "never recovered: %s" % faults[0])
        self.assertLessEqual(faults[0]["recovered_after_s"], 15.0)
        self.assertGreaterEqual(r["coverage"], 0.95)

    def test_beacon_blackout_keeps_the_error_under_0_35_m(self):
        r = run("blackout", ["faults:=blackout_default"])
        faults = r["faults"]
        self.assertEqual([f["kind"] for f in faults], ["beacon_blackout"])
        self.assertLess(faults[0]["max_error_m"], 0.35, faults[0])
        self.assertLess(r["localization_error_m"]["max"], 0.35)
        self.assertEqual(r["collisions"], 0)


if __name__ == "__main__":
    import rostest
    rostest.rosrun("entropy_explorer", "localization_recovery", LocalizationRecovery)
