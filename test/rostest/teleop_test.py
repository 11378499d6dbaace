#!/usr/bin/env python3
"""teleop.launch (rviz:=false teleop:=false) runs the simulator free-running at wall-clock pace
with localization, mapping and metrics. This checker is the teleop: it publishes cmd_vel at
10 Hz, as teleop_keyboard does, driving east along the default world's corridor for DRIVE_S sim
seconds, and checks that

- /map (frame map, with observed cells), /pose (frame map) and /metrics all arrive;
- the true robot went where the commands took it, within a bound from the plant's noise;
- the estimate on /pose followed it (it ends near the true robot);
- /metrics has one message per step, consecutive, with the coverage rising and the entropy
  falling while the robot drives.

Bounds: the plant adds N(0, sigma_u^2) per axis to every step's command (sigma_u from
config/simulator.yaml), so after n steps the drift per axis has std sigma_u dt sqrt(n); the
bounds are 5 of those, plus one step of command latency at each end of the drive."""
import math
import os
import sys
import time
import unittest

import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry

from entropy_explorer.msg import Metrics

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import ee_runs  # noqa: E402

SIMULATOR = ee_runs.package_config("simulator.yaml")
DT_S = SIMULATOR["dt_s"]
SIGMA_U = SIMULATOR["control_noise_std_mps"]
SPEED_MPS = 0.5   # teleop_keyboard's starting speed
DRIVE_S = 6.0     # east from the default start (1.5, 7.2) to about (4.5, 7.2), inside the corridor
WALL_TIMEOUT_S = 60.0


class Latest:
    def __init__(self, topic, kind):
        self.msgs = []
        rospy.Subscriber(topic, kind, self.msgs.append, queue_size=100)

    def last(self):
        return self.msgs[-1] if self.msgs else None


def position(msg):
    p = msg.pose.pose.position
    return p.x, p.y


class TeleopStack(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("teleop_checker")
        cls.map = Latest("/map", OccupancyGrid)
        cls.pose = Latest("/pose", PoseWithCovarianceStamped)
        cls.metrics = Latest("/metrics", Metrics)
        cls.truth = Latest("/ground_truth", Odometry)
        cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=10)
        limit = time.monotonic() + WALL_TIMEOUT_S  # wall: guards a start that never comes
        # The metrics' entropy is NaN until the first map has been measured: wait for it too.
        while not (cls.pose.last() and cls.truth.last() and cls.metrics.last() and
                   math.isfinite(cls.metrics.last().normalized_entropy) and cmd.get_num_connections()):
            if time.monotonic() > limit or rospy.is_shutdown():
                raise AssertionError("no pose / ground_truth / metrics with an entropy / cmd_vel subscriber after %.0f s wall"
                                     % WALL_TIMEOUT_S)
            time.sleep(0.05)
        cls.truth_start = position(cls.truth.last())
        cls.steps_before = len(cls.truth.msgs)
        cls.metrics_before = cls.metrics.last()
        east = Twist()
        east.linear.x = SPEED_MPS
        t_end = rospy.get_time() + DRIVE_S  # sim time (use_sim_time)
        rate = rospy.Rate(10)
        while rospy.get_time() < t_end and not rospy.is_shutdown():
            cmd.publish(east)
            rate.sleep()
        cmd.publish(Twist())
        rospy.sleep(1.0)  # the command decays; the last steps reach every stage
        cls.truth_end = position(cls.truth.last())
        cls.pose_end = position(cls.pose.last())
        cls.metrics_end = cls.metrics.last()

    def test_map_pose_and_metrics_come_up(self):
        m = self.map.last()
        self.assertIsNotNone(m)
        self.assertEqual(m.header.frame_id, "map")
        self.assertGreater(sum(1 for v in m.data if v >= 0), 100)  # observed cells
        self.assertEqual(self.pose.last().header.frame_id, "map")
        self.assertIsNotNone(self.metrics_end)

    def test_robot_went_where_the_teleop_drove_it(self):
        n = DRIVE_S / DT_S
        drift = 5.0 * SIGMA_U * DT_S * math.sqrt(n + 20)  # + the 1 s of decay after the drive
        latency = 2 * SPEED_MPS * DT_S
        dx = self.truth_end[0] - self.truth_start[0]
        dy = self.truth_end[1] - self.truth_start[1]
        # command_timeout_s (sim) of decay may add a few steps at the commanded speed
        extra = SPEED_MPS * SIMULATOR["command_timeout_s"]
        self.assertGreater(dx, SPEED_MPS * DRIVE_S - latency - drift, (dx, dy))
        self.assertLess(dx, SPEED_MPS * DRIVE_S + extra + latency + drift, (dx, dy))
        self.assertLess(abs(dy), drift, (dx, dy))

    def test_estimate_follows_the_robot(self):
        error = math.hypot(self.pose_end[0] - self.truth_end[0], self.pose_end[1] - self.truth_end[1])
        # The robot drove ~3 m: an estimate that did not follow it would be off by metres; SLAM
        # on this world stays within 0.15 m of the truth (README).
        self.assertLess(error, 0.3, (self.pose_end, self.truth_end))

    def test_metrics_every_step_coverage_up_entropy_down(self):
        steps = [m.step for m in self.metrics.msgs]
        self.assertEqual(steps, list(range(steps[0], steps[0] + len(steps))))
        self.assertGreater(len(steps), DRIVE_S / DT_S)
        self.assertGreater(self.metrics_end.coverage, self.metrics_before.coverage)
        self.assertLess(self.metrics_end.normalized_entropy, self.metrics_before.normalized_entropy)


if __name__ == "__main__":
    import rostest
    rostest.rosrun("entropy_explorer", "teleop", TeleopStack)
