#!/usr/bin/env python3
"""Fault injection through explore.launch faults:=FILE, each run a separate roslaunch on its
own master:

- a fault file with an unknown kind, a missing key, a negative time and a kidnap target inside
  a wall stops the launch quickly, and the output names every entry and key;
- a 20 s run on `default` with a kidnap at 10 s and a beacon blackout over [4, 8) s: the bag's
  simulator/status lists each fault at exactly the steps it acts, the ground truth jumps to the
  kidnap target while the odometry does not, no beacon is observed during the blackout, and
  the results JSON has one "faults" entry per fault with the kind and the window.
"""
import json
import math
import os
import sys
import tempfile
import unittest

import rosbag

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import ee_runs  # noqa: E402


# Step k is stamped start_time_s + k dt_s (config/simulator.yaml), here in integer ns.
START_NS, DT_NS = ee_runs.step_clock_ns()
KIDNAP_TO = (12.0, 8.0)

BAD = """faults:
  - {kind: teleport, at_s: 5.0, to: [3.0, 3.0]}
  - {kind: beacon_blackout, from_s: 1.0}
  - {kind: lidar_dropout, from_s: -2.0, to_s: 4.0, fraction: 0.5}
  - {kind: kidnap, at_s: 10.0, to: [2.5, 2.0]}
"""
GOOD = """faults:
  - {kind: beacon_blackout, from_s: 4.0, to_s: 8.0}
  - {kind: kidnap, at_s: 10.0, to: [%g, %g]}
""" % KIDNAP_TO


def step_of(msg):
    return (msg.header.stamp.to_nsec() - START_NS) // DT_NS


class Faults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ee_faults_")
        good = os.path.join(cls.tmp, "good.yaml")
        with open(good, "w") as f:
            f.write(GOOD)
        cls.bag = os.path.join(cls.tmp, "run.bag")
        cls.results = os.path.join(cls.tmp, "run.json")
        cls.code, cls.out = ee_runs.launch_and_wait(
            ["world:=default", "seed:=0", "faults:=" + good, "max_sim_time:=20",
             "record:=" + cls.bag, "results:=" + cls.results], timeout_s=300)
        with open(os.path.join(cls.tmp, "run.log"), "w") as f:
            f.write(cls.out)

    def test_bad_file_stops_the_launch_naming_every_entry_and_key(self):
        bad = os.path.join(self.tmp, "bad.yaml")
        with open(bad, "w") as f:
            f.write(BAD)
        code, out = ee_runs.launch_and_wait(["world:=default", "faults:=" + bad,
                                             "max_sim_time:=5"], timeout_s=120)
        self.assertNotEqual(code, -1, "a bad fault file must not hang the launch")
        for text in [bad + ":2: faults[0].kind: unknown kind 'teleport'",
                     bad + ":3: faults[1].to_s: missing",
                     bad + ":4: faults[2].from_s: -2 must be a finite time >= 0 s",
                     bad + ":5: faults[3].to: (2.5, 2) is inside a wall"]:
            self.assertIn(text, out)

    def test_faults_are_in_the_bag(self):
        self.assertTrue(os.path.exists(self.bag), "no bag; launch output tail:\n" + self.out[-3000:])
        active, kidnaps, truth, odom, seen = {}, {}, {}, {}, {}
        with rosbag.Bag(self.bag) as bag:
            for topic, msg, _ in bag.read_messages(
                    topics=["/simulator/status", "/ground_truth", "/odom", "/beacons/observed"]):
                k = step_of(msg)
                if topic == "/simulator/status":
                    active[k] = list(zip(msg.active_faults, msg.active_fault_indices))
                    kidnaps[k] = msg.kidnaps
                elif topic == "/ground_truth":
                    truth[k] = (msg.pose.pose.position.x, msg.pose.pose.position.y)
                elif topic == "/odom":
                    odom[k] = (msg.pose.pose.position.x, msg.pose.pose.position.y)
                else:
                    seen[k] = len(msg.positions)
        self.assertEqual(sorted(active), list(range(201)))
        for k in range(201):
            expected = []
            if 40 <= k < 80:
                expected.append(("beacon_blackout", 0))
            if k == 100:
                expected.append(("kidnap", 1))
            self.assertEqual(active[k], expected, "step %d" % k)
            self.assertEqual(kidnaps[k], 1 if k >= 100 else 0, "step %d" % k)
        self.assertEqual([k for k in range(40, 80) if seen[k] > 0], [])
        self.assertGreater(sum(seen[k] for k in range(40)), 0)
        self.assertEqual(truth[100], KIDNAP_TO)
        self.assertGreater(math.dist(truth[99], truth[100]), 1.0)
        self.assertLess(math.dist(odom[99], odom[100]), 0.2)  # one step of motion, not a jump

    def test_faults_are_in_the_results(self):
        self.assertTrue(os.path.exists(self.results),
                        "no results; launch output tail:\n" + self.out[-3000:])
        with open(self.results) as f:
            data = json.load(f)
        faults = data["faults"]
        self.assertEqual([(f["kind"], f["start_s"], f["end_s"]) for f in faults],
                         [("beacon_blackout", 4.0, 8.0), ("kidnap", 10.0, 10.0)])
        for f in faults:
            self.assertEqual(sorted(f), ["end_s", "kind", "max_error_m", "recovered_after_s",
                                         "start_s"])
            self.assertIsNotNone(f["max_error_m"])
        # The kidnap moved the truth ~8 m from where the estimate was.
        self.assertGreater(faults[1]["max_error_m"], 1.0)


if __name__ == "__main__":
    import rostest
    rostest.rosrun("entropy_explorer", "faults", Faults)
