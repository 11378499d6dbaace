#!/usr/bin/env python3
"""Print a short summary of a recorded run: steps, sim time, collisions, path length, and the
final error of the odometry (and of the SLAM estimate when `pose` was recorded).

usage: summarize_run.py BAG"""
import math
import sys

import rosbag


def main(path):
    truth, odom, pose = {}, {}, {}
    status = None
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages():
            name = topic.lstrip("/")
            if name == "ground_truth":
                truth[msg.header.stamp.to_nsec()] = (msg.pose.pose.position.x, msg.pose.pose.position.y)
            elif name == "odom":
                odom[msg.header.stamp.to_nsec()] = (msg.pose.pose.position.x, msg.pose.pose.position.y)
            elif name == "pose":
                pose[msg.header.stamp.to_nsec()] = (msg.pose.pose.position.x, msg.pose.pose.position.y)
            elif name == "simulator/status":
                status = msg
    if not truth:
        print("%s: no ground_truth messages" % path)
        return 1
    stamps = sorted(truth)
    print("bag:              %s" % path)
    print("steps recorded:   %d (sim %.1f s .. %.1f s)" % (len(stamps), stamps[0] * 1e-9, stamps[-1] * 1e-9))
    if status is not None:
        print("collisions:       %d" % status.collisions)
        print("path length:      %.2f m" % status.path_length_m)
        print("rejected cmd_vel: %d, watchdog re-sends: %d, advances without command: %d"
              % (status.rejected_commands, status.watchdog_resends, status.watchdog_advances))
    for label, est in (("odometry", odom), ("SLAM", pose)):
        common = [s for s in stamps if s in est]
        if not common:
            continue
        errors = [math.dist(truth[s], est[s]) for s in common]
        print("%-17s final %.3f m, mean %.3f m, max %.3f m" % (label + " error:", errors[-1],
              sum(errors) / len(errors), max(errors)))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
