#!/usr/bin/env python3
"""Building-scale exploration on the Intel Research Lab floor (../shared/data/buildings/), each
run a separate `roslaunch explore.launch` on its own master:

- `entropy`, `frontier` and `entropy_gain` (seed 1) each reach 95 % coverage of the reachable
  free area within the sim-time bound below, with zero collisions;
- an inflation file that is missing, or whose narrow-passage margin is not below the usual
  margin, fails fast and names what is wrong.

Sim-time bound: the floor's largest free component is 538 m^2 (counted from the map image at
0.1 m), mostly corridors and rooms 2-4 m wide. The LiDAR sees both walls of such a corridor, so
covering it needs about 538 / 2 = 270 m of travel, and twice that, 540 m, since the rooms and
dead-end corridors are walked in and out again. The follower slows to 0.3 m/s where the mapped
clearance is under 0.35 m, which is most of this floor; at a mean 0.6 m/s the 540 m take
900 s, the bound. (Measured: time to 95 % was 345-603 s for the three selectors on seeds 1-3.)
"""
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import ee_runs  # noqa: E402

WORLD = os.path.realpath(os.path.join(HERE, "..", "..", "..", "shared", "data", "buildings",
                                      "intel_lab.yaml"))
MAX_SIM_TIME_S = 900.0
SELECTORS = ("entropy", "frontier", "entropy_gain")
SEED = 1


class BuildingScale(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ee_building_scale_")
        cls.results = {}
        if not os.path.exists(WORLD):
            return
        for selector in SELECTORS:
            path = os.path.join(cls.tmp, "%s.json" % selector)
            code, out = ee_runs.launch_and_wait(
                ["world:=" + WORLD, "seed:=%d" % SEED, "goal_selector:=" + selector,
                 "results:=" + path, "max_sim_time:=%g" % MAX_SIM_TIME_S], timeout_s=600)
            with open(os.path.join(cls.tmp, "%s.log" % selector), "w") as f:
                f.write(out)
            cls.results[selector] = (code, out, ee_runs.load_json(path))

    def test_world_is_there(self):
        self.assertTrue(os.path.exists(WORLD), "missing %s (../shared beside the clone)" % WORLD)

    def check_selector(self, selector):
        code, out, data = self.results[selector]
        self.assertIsNotNone(data, "%s: no results JSON; launch output tail:\n%s" %
                             (selector, out[-3000:]))
        print("%s: coverage %.3f, time to 95 %% %s s, stop %s at %.0f s, collisions %d, "
              "SLAM error mean %.3f m" %
              (selector, data["coverage"], data["time_to_coverage_s"]["0.95"],
               data["stop_reason"], data["sim_time_s"], data["collisions"],
               data["localization_error_m"]["mean"]))
        t95 = data["time_to_coverage_s"]["0.95"]
        self.assertIsNotNone(t95, "%s did not reach 95 %%: %s" % (selector, data["coverage"]))
        self.assertLessEqual(t95, MAX_SIM_TIME_S)
        self.assertEqual(data["collisions"], 0, data)

    def test_entropy_reaches_95_percent_without_collisions(self):
        self.check_selector("entropy")

    def test_frontier_reaches_95_percent_without_collisions(self):
        self.check_selector("frontier")

    def test_entropy_gain_reaches_95_percent_without_collisions(self):
        self.check_selector("entropy_gain")

    def test_missing_inflation_file_fails_fast_naming_it(self):
        missing = os.path.join(self.tmp, "no_such_inflation.yaml")
        code, out = ee_runs.launch_and_wait(["inflation_params:=" + missing, "max_sim_time:=5"],
                                            timeout_s=120)
        self.assertNotEqual(code, -1, "a missing parameter file must not hang the launch")
        self.assertNotEqual(code, 0)
        self.assertIn(missing, out)

    def test_narrow_margin_not_below_the_margin_fails_fast_naming_it(self):
        bad = os.path.join(self.tmp, "bad_inflation.yaml")
        with open(bad, "w") as f:
            f.write("inflation: {margin_m: 0.2, narrow_margin_m: 0.25}\n")
        code, out = ee_runs.launch_and_wait(["inflation_params:=" + bad, "max_sim_time:=5"],
                                            timeout_s=120)
        self.assertNotEqual(code, -1, "a bad parameter must not hang the launch")
        self.assertIn("narrow_margin_m", out)
        self.assertIn("0.25", out)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("entropy_explorer", "building_scale", BuildingScale)
