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


def write_bag(path, last_step, skip=(), ring_last=None, metrics_steps=None):
    """A bag with every per-step topic at steps 0..last_step (ring topics to ring_last, metrics
    to metrics_steps - 1), but the (topic, step) pairs in `skip`."""
    import rosbag
    import rospy
    from geometry_msgs.msg import PoseStamped
    from rosgraph_msgs.msg import Clock
    start_ns, dt_ns = ee_runs.step_clock_ns()
    ring_last = last_step - 1 if ring_last is None else ring_last
    with rosbag.Bag(path, "w") as bag:
        for topic in ee_runs.SIMULATOR_PER_STEP + ee_runs.RING_PER_STEP:
            if topic == "/metrics":
                top = (last_step if metrics_steps is None else metrics_steps - 1)
            else:
                top = last_step if topic in ee_runs.SIMULATOR_PER_STEP else ring_last
            for k in range(top + 1):
                if (topic, k) in skip:
                    continue
                t = rospy.Time(nsecs=start_ns + k * dt_ns)
                if topic == "/clock":
                    msg = Clock(clock=t)
                else:
                    msg = PoseStamped()
                    msg.header.stamp = t
                bag.write(topic, msg, t)


class Bags(unittest.TestCase):
    def test_every_fifth_run_is_recorded_into_its_folder(self):
        with tempfile.TemporaryDirectory() as d:
            runs = soak.draw_runs(12, 5, d)
            recorded = [r.name for r, _ in runs if "record" in r.args]
            self.assertEqual(recorded, ["soak000", "soak005", "soak010"])
            for r, _ in runs:
                if "record" in r.args:
                    self.assertEqual(r.args["record"], os.path.join(os.path.abspath(r.out_dir), "run.bag"))

    def test_a_complete_bag_has_no_gap(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "run.bag")
            write_bag(path, 9)
            self.assertEqual(soak.bag_gaps(path, {"steps": 10}), [])

    def test_a_missing_step_a_cut_tail_and_missing_metrics_are_named(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "run.bag")
            write_bag(path, 9, skip={("/scan", 4)}, ring_last=6, metrics_steps=8)
            gaps = soak.bag_gaps(path, {"steps": 10})
            self.assertIn("/scan: 1 of 10 steps missing (first at step 4)", gaps)
            self.assertIn("/pose: 2 of 9 steps missing (first at step 7)", gaps)
            self.assertIn("/metrics: 2 of 10 steps missing (first at step 8)", gaps)
            self.assertNotIn("/odom", " ".join(gaps))
            run = finished(0, result())
            run.args = {"record": path}
            self.assertEqual(soak.classify(run), ["incomplete_bag"])

    def test_an_unreadable_bag_is_incomplete_and_named(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "run.bag")
            with open(path, "w") as f:
                f.write("not a bag")
            gaps = soak.bag_gaps(path, {"steps": 10})
            self.assertEqual(len(gaps), 1)
            self.assertTrue(gaps[0].startswith(path + ": unreadable"), gaps)
            missing = os.path.join(d, "none.bag")
            self.assertTrue(soak.bag_gaps(missing, {"steps": 1})[0].startswith(missing + ": unreadable"))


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
