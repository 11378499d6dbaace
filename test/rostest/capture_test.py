#!/usr/bin/python3
"""The offscreen capture of `make run` end to end: scripts/run.sh without a DISPLAY (so it starts
Xvfb + RViz itself) on `round_trip` for a short paced run, then the PNG frames are checked pixel
by pixel: they exist, they are not blank, and they show the map display's colours (free,
unknown, occupied or OctoMap cells) and the particles, in amounts derived from what the robot
must have seen. Missing Xvfb / RViz / ImageMagick / ffmpeg, or an RViz that does not come up,
fail the test with the reason; nothing is skipped.

Colours: rviz/explore.rviz draws the occupancy grid with RViz's `map` palette at alpha 1, unlit
(free = 255 grey, occupied = 0, unknown = (112, 137, 134)), under the entropy layer (`costmap`
palette at alpha 0.35: transparent for entropy 0, so observed free cells stay pure white;
unknown cells have the maximum entropy, magenta, so they show as 0.65 x (112, 137, 134) +
0.35 x (255, 0, 255) = (162, 89, 176)). OctoMap cells are cubes in config/mapping.yaml's
marker_colour (blue) on the occupied cells; their lit top faces are (0, 0, 230). A changed
config must update these (a failing count prints the colours it found most often)."""
import csv
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np
import yaml
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SIM_TIME_S = 20.0
INTERVAL_S = 2.0
# A grab takes 0.1-1.5 s of wall time on a loaded 2-core machine, and up to 3x that on a machine
# three times slower. Paced at 1x real time, the due times (every INTERVAL_S of sim) are 2 s of
# wall apart, so a grab of up to 4.5 s skips at most two of them: of the 10 due times within the
# run at least every third is taken, and the last frame taken is within a grab of the end, in
# the second half. A slower machine also slows the simulator, which only leaves more wall time
# per due time.
RTF = 1.0
DUE_TIMES = int(SIM_TIME_S / INTERVAL_S)
MIN_FRAMES = DUE_TIMES // 3
RVIZ_TIMEOUT_S = 120
# run.sh's whole run: RViz's start (RVIZ_TIMEOUT_S at most), then the launch, the paced run and
# the final frame and video; the part after RViz is given ten times the run's wall length plus
# two minutes. capture.test's time-limit must exceed this.
WALL_TIMEOUT_S = RVIZ_TIMEOUT_S + 10 * SIM_TIME_S / RTF + 120

FREE = (255, 255, 255)
UNKNOWN = (162, 89, 176)
OCCUPIED = (0, 0, 0)
OCTOMAP = (0, 0, 230)
PARTICLES = (200, 130, 255)
TOLERANCE = 12  # per channel: the palette colours are drawn unlit and exact; 12 absorbs blending


def near(img, colour, tol=TOLERANCE):
    return np.abs(img - np.array(colour, dtype=np.int16)).max(axis=2) <= tol


def top_colours(img, n=8):
    packed = (img[..., 0].astype(np.int32) << 16) | (img[..., 1].astype(np.int32) << 8) | img[..., 2]
    cols, counts = np.unique(packed.ravel(), return_counts=True)
    order = np.argsort(-counts)[:n]
    return ", ".join("(%d, %d, %d) x%d" % (cols[i] >> 16, (cols[i] >> 8) & 255, cols[i] & 255,
                                           counts[i]) for i in order)


def load(path):
    """Every second pixel in x and y (counts below are x 4): 4x less numpy work, which matters
    on a loaded machine; a 1-pixel line still leaves every second pixel along it."""
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.int16)[::2, ::2]


class OffscreenCapture(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        missing = [(tool, pkg) for tool, pkg in (("Xvfb", "xvfb"), ("rviz", "rviz"),
                                                ("import", "imagemagick"), ("ffmpeg", "ffmpeg"),
                                                ("xdpyinfo", "x11-utils"))
                   if shutil.which(tool) is None]
        if missing:
            raise AssertionError("the offscreen capture needs %s (Debian packages: %s)" % (
                ", ".join(t for t, _ in missing), " ".join(p for _, p in missing)))
        cls.out = tempfile.mkdtemp(prefix="ee_capture_")
        env = dict(os.environ, RUN_DIR=cls.out, WORLD="round_trip", SEED="1", RTF=str(RTF),
                   CAPTURE_INTERVAL_S=str(INTERVAL_S), RVIZ_TIMEOUT_S=str(RVIZ_TIMEOUT_S),
                   EXTRA_ARGS="max_sim_time:=%g" % SIM_TIME_S)
        for var in ("DISPLAY", "XVFB_DISPLAY", "WAYLAND_DISPLAY"):
            env.pop(var, None)
        try:
            p = subprocess.run([os.path.join(ROOT, "scripts", "run.sh")], env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               timeout=WALL_TIMEOUT_S)
            cls.code, cls.log = p.returncode, p.stdout.decode(errors="replace")
        except subprocess.TimeoutExpired as e:
            cls.code = -1
            cls.log = (e.stdout or b"").decode(errors="replace") + "\n[run.sh timed out]"
        with open(os.path.join(cls.out, "run_sh.log"), "w") as f:
            f.write(cls.log)
        cls.frames_dir = os.path.join(cls.out, "frames")
        cls.final = os.path.join(cls.out, "final.png")
        cls.scale = None
        rviz_file = os.path.join(cls.out, "explore.rviz")  # the view run.sh fitted to the world
        if os.path.exists(rviz_file):
            with open(rviz_file) as f:
                cls.scale = yaml.safe_load(f)["Visualization Manager"]["Views"]["Current"]["Scale"]

    def context(self):
        rviz_log = os.path.join(self.out, "rviz.log")
        tail = "(no rviz.log)"
        if os.path.exists(rviz_log):
            with open(rviz_log) as f:
                tail = f.read()[-1500:]
        return "\nrun.sh output (tail):\n%s\nrviz.log (tail):\n%s\nrun folder: %s" % (
            self.log[-2500:], tail, self.out)

    def captured(self):
        if not os.path.isdir(self.frames_dir):
            return []
        with open(os.path.join(self.frames_dir, "frames.csv")) as f:
            rows = [r for r in csv.DictReader(f) if r["sim_time_s"] != "final"]
        return rows

    def test_run_succeeds_and_captures(self):
        self.assertEqual(self.code, 0, "run.sh failed" + self.context())
        self.assertIn("final frame:", self.log, "no capture reported" + self.context())
        self.assertTrue(os.path.exists(self.final), "no final.png" + self.context())
        self.assertIsNotNone(self.scale, "run.sh wrote no fitted explore.rviz" + self.context())

    def test_frames_follow_sim_time(self):
        rows = self.captured()
        # At least every third due time is taken (see RTF).
        self.assertGreaterEqual(len(rows), MIN_FRAMES,
                                "too few frames: %s%s" % (rows, self.context()))
        times = [float(r["sim_time_s"]) for r in rows]
        # Frame k is taken at the first clock in its own interval: one frame per interval.
        bins = [int((t - times[0]) / INTERVAL_S + 1e-6) for t in times]
        self.assertEqual(bins, sorted(set(bins)), "frames share an interval: %s" % times)
        self.assertGreaterEqual(times[-1], times[0] + SIM_TIME_S / 2, times)
        for r in rows:
            self.assertTrue(os.path.exists(os.path.join(self.frames_dir,
                                                        "frame_%05d.png" % int(r["frame"]))))
        self.assertTrue(os.path.exists(os.path.join(self.out, "run.mp4")), self.context())

    def test_final_frame_shows_the_map_and_particles(self):
        self.assertTrue(os.path.exists(self.final), "no final.png" + self.context())
        self.assertIsNotNone(self.scale)
        img = load(self.final)
        self.assertGreater(img.std(), 20.0, "final frame is blank: " + top_colours(img))
        m2 = float(self.scale) ** 2  # pixels per square metre
        counts = {name: 4 * int(near(img, c).sum())
                  for name, c in (("free", FREE), ("unknown", UNKNOWN), ("occupied", OCCUPIED),
                                  ("octomap", OCTOMAP), ("particles", PARTICLES))}
        found = "counts %s at %.1f px/m; most frequent colours: %s" % (
            counts, float(self.scale), top_colours(img))
        # Free: the first 360-degree scan from the start (2.5, 3.0), 5 m range, already sees
        # >= 20 m^2 of the room; ask for a quarter of that (rays are 0.26 m apart at 5 m).
        self.assertGreater(counts["free"], 5.0 * m2, found)
        # Unknown: the grid's 1 m margin around the 10 x 8 m room is never observed
        # (12 x 10 - 10 x 8 = 40 m^2); ask for half of it (markers and text may cover some).
        self.assertGreater(counts["unknown"], 20.0 * m2, found)
        # Occupied (grid cells, or the OctoMap cubes drawn on them): the walls 2.5 m and 3 m from
        # the start are in range of the first scan; 2 m of 0.1 m cells is 0.2 m^2.
        self.assertGreater(counts["occupied"] + counts["octomap"], 0.2 * m2, found)
        # Particles: one 0.2 m flat arrow is >= 0.2 m x scale pixels long; ask for half. With the
        # LiDAR in the filter the converged cloud is a few cm wide and can lie wholly under the
        # estimate's own arrow (drawn on top); then the bag must show exactly that: the last
        # PoseArray has >= 100 particles, all within the arrow's 0.2 m of the published pose.
        if counts["particles"] <= 0.1 * float(self.scale):
            spread = self.last_cloud_spread()
            self.assertIsNotNone(spread, "no particles in the bag; " + found)
            self.assertGreaterEqual(spread[0], 100, found)
            self.assertLess(spread[1], 0.2, "particles not drawn and not under the pose arrow; "
                            "cloud %s; %s" % (spread, found))

    def last_cloud_spread(self):
        """(particles, largest distance from the pose) of the bag's last PoseArray, or None."""
        import math
        import rosbag
        cloud, poses = None, {}
        with rosbag.Bag(os.path.join(self.out, "run.bag")) as bag:
            for topic, msg, _ in bag.read_messages(topics=["/particles", "/pose"]):
                if topic == "/particles":
                    cloud = msg
                else:
                    poses[msg.header.stamp.to_nsec()] = msg.pose.pose.position
        pose = poses.get(cloud.header.stamp.to_nsec()) if cloud is not None else None
        if cloud is None or pose is None or not cloud.poses:
            return None
        far = max(math.hypot(p.position.x - pose.x, p.position.y - pose.y) for p in cloud.poses)
        return len(cloud.poses), far

    def test_frames_are_not_blank_and_the_map_grows(self):
        rows = self.captured()
        self.assertGreaterEqual(len(rows), MIN_FRAMES, self.context())
        m2 = float(self.scale) ** 2
        free = []
        for r in rows:
            img = load(os.path.join(self.frames_dir, "frame_%05d.png" % int(r["frame"])))
            # Even the first frame, before the first map arrives, shows the true world's walls
            # and beacons on the background (std ~10); a failed or empty render is uniform.
            self.assertGreater(img.std(), 2.0, "frame %s is blank: %s" % (r, top_colours(img)))
            free.append(4 * int(near(img, FREE).sum()))
        # The last regular frame is in the second half of the run (asserted above): the map,
        # published every 1 s of sim, shows the free space by then.
        self.assertGreater(free[-1], 5.0 * m2, "free pixels per frame: %s" % free)
        self.assertGreaterEqual(free[-1], free[0], "free pixels per frame: %s" % free)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("entropy_explorer", "capture", OffscreenCapture)
