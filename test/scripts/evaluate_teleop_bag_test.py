#!/usr/bin/env python3
"""Unit tests of `make evaluate TELEOP_BAG=...` (scripts/evaluate.py --teleop-bag and
scripts/eval/exploration.py's teleop reading): a missing file, a file that is not a bag, and a bag
without metrics or map messages are refused before any run, each with a message naming the file
and what is wrong; --teleop-bag without experiment C is refused; a bag's driver label (the
scripted keyboard teleop's, or none) and its map-only entropy curve; the series helpers' known
answers. Bags are written here with Debian's rosbag module; no ROS master."""
import contextlib
import io
import os
import sys
import tempfile
import unittest

import rosbag
import rospy
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import String

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import evaluate  # noqa: E402
from eval import bagdata, exploration  # noqa: E402


def write_bag(path, messages):
    """messages: [(topic, msg, t_s)]."""
    with rosbag.Bag(path, "w") as bag:
        for topic, msg, t in messages:
            bag.write(topic, msg, rospy.Time.from_sec(t))
    return path


def grid(t_s, data):
    g = OccupancyGrid()
    g.header.stamp = rospy.Time.from_sec(t_s)
    g.info.width, g.info.height, g.info.resolution = len(data), 1, 0.1
    g.data = data
    return g


class TeleopBagArgument(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="ee_teleop_arg_")

    def refused(self, argv):
        err = io.StringIO()
        with contextlib.redirect_stderr(err), self.assertRaises(SystemExit) as e:
            evaluate.parse_args(argv)
        self.assertEqual(e.exception.code, 2)
        return err.getvalue()

    def test_missing_bag(self):
        path = os.path.join(self.dir, "nope.bag")
        self.assertIn("--teleop-bag: no such file: %s" % path, self.refused(["--teleop-bag", path]))

    def test_not_a_bag(self):
        path = os.path.join(self.dir, "notes.bag")
        with open(path, "w") as f:
            f.write("this is not a bag\n")
        self.assertIn("--teleop-bag: %s is not a readable bag" % path, self.refused(["--teleop-bag", path]))

    def test_bag_without_metrics_or_map(self):
        path = write_bag(os.path.join(self.dir, "chat.bag"), [("/chatter", String(data="hi"), 1.0)])
        text = self.refused(["--teleop-bag", path])
        self.assertIn("--teleop-bag: %s has no metrics and no map messages (topics: chatter)" % path, text)

    def test_teleop_bag_needs_experiment_c(self):
        path = write_bag(os.path.join(self.dir, "map.bag"), [("/map", grid(1.0, [-1, 0]), 1.0)])
        self.assertIn("--teleop-bag is compared in experiment C", self.refused(["--teleop-bag", path, "--only", "A"]))
        self.assertEqual(evaluate.parse_args(["--teleop-bag", path, "--only", "C"]).teleop_bag, path)


class ReadTeleop(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="ee_teleop_read_")
        # Two cells: unknown (entropy 1) and free (P = 0, entropy 0), then both free.
        self.maps = [("/map", grid(1.0, [-1, 0]), 1.0), ("/map", grid(3.0, [0, 0]), 3.0)]

    def test_map_only_bag_without_driver(self):
        t = exploration.read_teleop(write_bag(os.path.join(self.dir, "a.bag"), self.maps))
        self.assertEqual(t["label"], "keyboard teleop")
        self.assertIn("unnamed driver", t["driver"])
        self.assertIsNone(t["coverage"])
        self.assertEqual(list(t["t"]), [0.0, 2.0])
        self.assertAlmostEqual(t["normalized_entropy"][0], 0.5)
        self.assertAlmostEqual(t["normalized_entropy"][1], 0.0)

    def test_scripted_driver_label(self):
        text = "scripted keyboard teleop: plan config/teleop/default_plan.txt (26 presses, 91.2 s)"
        path = write_bag(os.path.join(self.dir, "b.bag"),
                         self.maps + [("/" + bagdata.DRIVER_TOPIC, String(data=text), 1.0)])
        t = exploration.read_teleop(path)
        self.assertEqual(t["label"], "scripted keyboard teleop")
        self.assertEqual(t["driver"], text)

    def test_bad_bag_is_named(self):
        path = write_bag(os.path.join(self.dir, "c.bag"), [("/chatter", String(data="hi"), 1.0)])
        with self.assertRaises(ValueError) as e:
            exploration.read_teleop(path)
        self.assertIn("teleop bag: %s has no metrics and no map messages" % path, str(e.exception))


class SeriesHelpers(unittest.TestCase):
    def test_time_to_level_is_the_first_step_at_the_level(self):
        t, c = [0.0, 0.1, 0.2, 0.3], [0.5, 0.89, 0.9, 0.95]
        self.assertEqual(bagdata.time_to_level(t, c, 0.9), 0.2)
        self.assertIsNone(bagdata.time_to_level(t, c, 0.99))

    def test_value_at_is_the_last_value_not_after_the_time(self):
        t, h = [0.0, 0.1, 0.2], [1.0, 0.8, 0.6]
        self.assertEqual(bagdata.value_at(t, h, 0.15), 0.8)
        self.assertEqual(bagdata.value_at(t, h, 0.1), 0.8)
        self.assertEqual(bagdata.value_at(t, h, 5.0), 0.6)  # a run that ended sooner: its last
        self.assertIsNone(bagdata.value_at(t, h, -1.0))


if __name__ == "__main__":
    import rosunit
    # --gtest_output=xml:PATH (from CMakeLists.txt) names the result file.
    rosunit.unitrun("entropy_explorer", "evaluate_teleop_bag", "__main__")
