#!/usr/bin/env python3
"""Recording end to end: a short unpaced lockstep run of explore.launch with record:=BAG (its own
roslaunch on its own master), then the bag is opened with Debian's rosbag module and checked:

- it was closed (BAG exists, BAG.active does not), lz4-compressed, and has every topic of the
  default set that explore.launch publishes;
- every topic promised once per step has exactly one message at each step's stamp, no step
  missing, none outside the run, bag time = header stamp (only a watchdog re-send may repeat a
  stamp, and the simulator counts those);
- /tf has odom->base_link, map->base_link_truth and map->odom at every step;
- the results JSON of the same run counts the same steps;
- map_from_bag builds a map from the bag, using every scan.

The same run recorded by `rosbag record -a` beside the launch, in a process of its own
(rosbag_record_beside.launch), is checked for the same steps on the same per-step topics: the
simulator paces itself to what subscribers outside the manager have read, so none is lost.

The simulator's own topics cover every step up to the last. It ends the run at max_sim_time
without waiting for the ring, so for the last step the stages after it (pose, plan, command, ...)
may not have published before the shutdown: those are checked on every step but the last.
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import rosbag

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import ee_runs  # noqa: E402


# Step k is stamped start_time_s + k dt_s (config/simulator.yaml), here in integer ns.
START_NS, DT_NS = ee_runs.step_clock_ns()
PARTICLES_EVERY_N_STEPS = ee_runs.package_config("localization.yaml")["particles_every_n_steps"]

MAX_SIM_TIME_S = 20.0

SIMULATOR_PER_STEP = ee_runs.SIMULATOR_PER_STEP
RING_PER_STEP = ee_runs.RING_PER_STEP
# Published on some steps only (every N steps, or latched once).
SOMETIMES = ["/particles", "/map", "/world/markers", "/tf", "/cmd_vel"]
TF_EVERY_STEP = [("odom", "base_link"), ("map", "base_link_truth")]
TF_RING = [("map", "odom")]


# explore.launch on a private master, waited for: (returncode, output); -1 = timed out.
launch = ee_runs.launch_and_wait


def stamp_ns(msg):
    if hasattr(msg, "header"):
        return msg.header.stamp.to_nsec()
    if hasattr(msg, "clock"):
        return msg.clock.to_nsec()
    return None


class RecordedRun(unittest.TestCase):
    """A run and its bag, read once per class: LAUNCH with ARGS, the bag at bag_path."""
    LAUNCH = "explore.launch"

    @classmethod
    def launch_args(cls):
        return ["world:=default", "seed:=1", "record:=" + cls.bag_path,
                "results:=" + cls.results_path, "max_sim_time:=%g" % MAX_SIM_TIME_S]

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ee_recording_")
        cls.bag_path = os.path.join(cls.tmp, "run.bag")
        cls.results_path = os.path.join(cls.tmp, "run.json")
        cls.code, cls.out = launch(cls.launch_args(), timeout_s=180, launch=cls.LAUNCH)
        with open(os.path.join(cls.tmp, "launch.log"), "w") as f:
            f.write(cls.out)
        cls.messages = {}  # topic -> [(bag time ns, msg)]
        if os.path.exists(cls.bag_path):
            with rosbag.Bag(cls.bag_path) as bag:
                cls.compression = bag.get_compression_info().compression
                for topic, msg, t in bag.read_messages():
                    cls.messages.setdefault(topic, []).append((t.to_nsec(), msg))
        statuses = [m for _, m in cls.messages.get("/simulator/status", [])]
        cls.steps = max([s.step for s in statuses], default=-1) + 1
        cls.resends = max([s.watchdog_resends for s in statuses], default=0)

    def setUp(self):
        self.assertTrue(os.path.exists(self.bag_path),
                        "no bag was written; launch output tail:\n" + self.out[-3000:])

    def expected(self, last_step):
        return [START_NS + k * DT_NS for k in range(last_step + 1)]

    BAG_TIME_IS_STAMP = True
    # Waiting for remote subscribers, the simulator publishes /clock at the step before step 0.
    PRE_START_CLOCK = False

    def check_once_per_step(self, topic, last_step):
        entries = self.messages.get(topic, [])
        if topic == "/clock" and self.PRE_START_CLOCK:
            entries = [(t, m) for t, m in entries if stamp_ns(m) != START_NS - DT_NS]
        stamps = [stamp_ns(m) for _, m in entries]
        expected = self.expected(last_step)
        if self.BAG_TIME_IS_STAMP:
            for t, m in entries:
                self.assertEqual(t, stamp_ns(m), "%s: bag time is not the header stamp" % topic)
        in_run = [s for s in stamps if s <= expected[-1]]
        missing = sorted(set(expected) - set(in_run))
        self.assertFalse(missing, "%s: %d of %d steps missing, the first at stamp %s ns" % (
            topic, len(missing), len(expected), missing[:1]))
        self.assertEqual(sorted(set(in_run)), expected,
                         "%s: steps missing or off the step grid" % topic)
        self.assertLessEqual(len(stamps) - len(set(stamps)), self.resends,
                             "%s: a stamp repeats without a watchdog re-send" % topic)
        self.assertTrue(all(s <= expected[-1] + DT_NS for s in stamps),
                        "%s: a stamp after the run's end" % topic)

    def test_simulator_topics_once_per_step(self):
        for topic in SIMULATOR_PER_STEP:
            self.check_once_per_step(topic, self.steps - 1)

    def test_ring_topics_once_per_step(self):
        for topic in RING_PER_STEP:
            self.check_once_per_step(topic, self.steps - 2)

    def test_run_has_the_steps_of_its_sim_time(self):
        # Steps 0 .. max_sim_time / dt: the simulator stops once it has simulated max_sim_time.
        self.assertEqual(self.steps, int(round(MAX_SIM_TIME_S * 1e9 / DT_NS)) + 1)


class Recording(RecordedRun):

    def test_bag_is_closed_and_lz4(self):
        self.assertFalse(os.path.exists(self.bag_path + ".active"))
        self.assertEqual(self.compression, "lz4")

    def test_every_topic_is_present(self):
        for topic in SIMULATOR_PER_STEP + RING_PER_STEP + SOMETIMES:
            self.assertIn(topic, self.messages, "topic %s missing from the bag" % topic)

    def test_cmd_vel_with_every_stamped_command(self):
        # cmd_vel has no stamp (written at the latest stamp the recorder saw, which may already
        # be the next step's): the controller publishes it with each cmd_vel_stamped.
        self.assertEqual(len(self.messages["/cmd_vel"]), len(self.messages["/cmd_vel_stamped"]))

    def test_status_step_matches_its_stamp(self):
        for _, s in self.messages["/simulator/status"]:
            self.assertEqual(s.header.stamp.to_nsec(), START_NS + s.step * DT_NS)

    def test_tf_complete_at_every_step(self):
        seen = {}
        for t, m in self.messages.get("/tf", []):
            for tr in m.transforms:
                key = (tr.header.frame_id.lstrip("/"), tr.child_frame_id.lstrip("/"))
                seen.setdefault(key, set()).add(tr.header.stamp.to_nsec())
        for pair, last in [(p, self.steps - 1) for p in TF_EVERY_STEP] + \
                          [(p, self.steps - 2) for p in TF_RING]:
            missing = set(self.expected(last)) - seen.get(pair, set())
            self.assertFalse(missing, "tf %s -> %s missing at %d steps" % (pair + (len(missing),)))

    def test_particles_every_n_steps(self):
        stamps = {stamp_ns(m) for _, m in self.messages["/particles"]}
        expected = {s for k, s in enumerate(self.expected(self.steps - 2))
                    if k % PARTICLES_EVERY_N_STEPS == 0}
        self.assertTrue(expected <= stamps, "particles missing at %s" % sorted(expected - stamps))

    def test_results_count_the_same_steps(self):
        with open(self.results_path) as f:
            results = json.load(f)
        self.assertIn(results["steps"], (self.steps - 1, self.steps))
        self.assertEqual(len(self.messages["/metrics"]), results["steps"])

    def test_map_from_bag_uses_every_scan(self):
        prefix = os.path.join(self.tmp, "from_bag")
        p = subprocess.run(["rosrun", "entropy_explorer", "map_from_bag", self.bag_path,
                            "--out", prefix], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           timeout=120)
        out = p.stdout.decode(errors="replace")
        self.assertEqual(p.returncode, 0, out)
        self.assertTrue(os.path.exists(prefix + ".pgm"), out)
        # The SLAM pose (map -> odom) of the last step may be cut off with it (module doc).
        tf_steps = self.steps - 1 if self.last_map_to_odom_missing() else self.steps
        self.assertIn("scans on /scan: %d, used %d, skipped %d" %
                      (self.steps, tf_steps, self.steps - tf_steps), out)

    def last_map_to_odom_missing(self):
        last = START_NS + (self.steps - 1) * DT_NS
        for _, m in self.messages.get("/tf", []):
            for tr in m.transforms:
                if tr.child_frame_id.lstrip("/") == "odom" and tr.header.stamp.to_nsec() == last:
                    return False
        return True


class RosbagRecordBeside(RecordedRun):
    """The same run recorded by `rosbag record -a` in a process of its own."""
    LAUNCH = "rosbag_record_beside.launch"
    # rosbag record stamps a message with the /clock time at which it arrived.
    BAG_TIME_IS_STAMP = False
    PRE_START_CLOCK = True

    @classmethod
    def launch_args(cls):
        return ["bag:=" + cls.bag_path, "results:=" + cls.results_path,
                "max_sim_time:=%g" % MAX_SIM_TIME_S]

    def test_recorder_was_paced_and_dropped_nothing(self):
        statuses = [m for _, m in self.messages["/simulator/status"]]
        self.assertGreaterEqual(max(s.remote_subscribers for s in statuses), 1,
                                "the simulator never saw rosbag record as a remote subscriber")
        self.assertEqual(statuses[-1].remote_messages_dropped, 0)
        self.assertEqual(statuses[-1].remote_subscribers_ignored, 0)

    def test_results_count_the_same_steps(self):
        with open(self.results_path) as f:
            results = json.load(f)
        self.assertIn(results["steps"], (self.steps - 1, self.steps))


def suite():
    """Both runs' tests, in one result file."""
    loader = unittest.TestLoader()
    return unittest.TestSuite([loader.loadTestsFromTestCase(Recording),
                               loader.loadTestsFromTestCase(RosbagRecordBeside)])


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("entropy_explorer", "recording", "__main__.suite")
