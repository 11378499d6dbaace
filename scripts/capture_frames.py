#!/usr/bin/python3
"""Grab the X display RViz draws on every `interval_s` of sim time, as PNG frames.

rosrun entropy_explorer capture_frames.py _display:=:99 _out_dir:=runs/x/frames _interval_s:=2.0

Frames are named frame_00000.png, ... in sim-time order; `frames.csv` next to them lists each
frame's sim time. Frame k is due at the first /clock at or after k * interval_s past the first
clock. A grab takes 0.1-1.5 s of wall time on a loaded machine: when the run is paced faster
than that, due times pass while a grab runs; they are counted as missed (one frame is taken for
the newest due time), logged at the end, and the fix is a lower real_time_factor or a longer
interval. The final frame after the run is run.sh's job (the display outlives this node)."""
import os
import subprocess

import rospy
from rosgraph_msgs.msg import Clock


class FrameGrabber:
    def __init__(self):
        self.display = rospy.get_param("~display", os.environ.get("DISPLAY", ":0"))
        self.out_dir = rospy.get_param("~out_dir", "frames")
        self.interval = float(rospy.get_param("~interval_s", 2.0))
        if not self.interval > 0:
            raise ValueError("~interval_s must be > 0, got %r" % self.interval)
        os.makedirs(self.out_dir, exist_ok=True)
        self.index = open(os.path.join(self.out_dir, "frames.csv"), "w")
        self.index.write("frame,sim_time_s\n")
        self.count = 0
        self.failed = 0
        self.missed = 0
        self.t0 = None
        self.next_k = 0
        # queue_size 1: clocks that arrive during a grab are dropped, the newest one is kept.
        rospy.Subscriber("/clock", Clock, self.on_clock, queue_size=1)

    def grab(self, t):
        path = os.path.join(self.out_dir, "frame_%05d.png" % self.count)
        result = subprocess.run(["import", "-display", self.display, "-window", "root", path],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        if result.returncode != 0:
            self.failed += 1
            rospy.logwarn_throttle(10, "capture failed: %s" % result.stderr.decode().strip())
            return
        self.index.write("%d,%.3f\n" % (self.count, t))
        self.index.flush()
        self.count += 1

    def on_clock(self, msg):
        t = msg.clock.to_sec()
        if self.t0 is None or t < self.t0:
            self.t0, self.next_k = t, 0
        k = int((t - self.t0) / self.interval + 1e-9)
        if k < self.next_k:
            return
        self.missed += k - self.next_k
        self.next_k = k + 1
        self.grab(t)

    def report(self):
        self.index.close()
        print("capture_frames: %d frames in %s, %d due times missed (grab slower than the pacing), "
              "%d grabs failed" % (self.count, self.out_dir, self.missed, self.failed), flush=True)


if __name__ == "__main__":
    rospy.init_node("capture_frames")
    grabber = FrameGrabber()
    rospy.on_shutdown(grabber.report)
    rospy.spin()
