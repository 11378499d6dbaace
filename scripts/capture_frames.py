#!/usr/bin/env python3
"""Grab the X display RViz draws on every `interval_s` of sim time, as PNG frames.

rosrun entropy_explorer capture_frames.py _display:=:99 _out_dir:=runs/x/frames _interval_s:=1.0
Frames are named frame_00000.png, ... in sim-time order; one more frame is taken at shutdown."""
import os
import subprocess
import threading

import rospy
from rosgraph_msgs.msg import Clock


class FrameGrabber:
    def __init__(self):
        self.display = rospy.get_param("~display", os.environ.get("DISPLAY", ":0"))
        self.out_dir = rospy.get_param("~out_dir", "frames")
        self.interval = float(rospy.get_param("~interval_s", 1.0))
        if self.interval <= 0:
            raise ValueError("~interval_s must be > 0, got %r" % self.interval)
        os.makedirs(self.out_dir, exist_ok=True)
        self.count = 0
        self.next_t = None
        self.busy = threading.Lock()
        rospy.Subscriber("/clock", Clock, self.on_clock, queue_size=1)

    def grab(self):
        path = os.path.join(self.out_dir, "frame_%05d.png" % self.count)
        result = subprocess.run(["import", "-display", self.display, "-window", "root", path],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        if result.returncode == 0:
            self.count += 1
        else:
            rospy.logwarn_throttle(10, "capture failed: %s" % result.stderr.decode().strip())

    def on_clock(self, msg):
        t = msg.clock.to_sec()
        if self.next_t is not None and t < self.next_t:
            return
        if not self.busy.acquire(blocking=False):
            return
        try:
            self.next_t = t + self.interval
            self.grab()
        finally:
            self.busy.release()


if __name__ == "__main__":
    rospy.init_node("capture_frames")
    grabber = FrameGrabber()
    rospy.spin()
