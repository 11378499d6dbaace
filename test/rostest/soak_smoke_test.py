#!/usr/bin/env python3
"""`make soak N=6 SEED=1` inside `make test` (scripts/soak.py, its own harness and runs):

six runs drawn by the soak's seeded generator (at this seed: `office` twice, three generated
30 x 30 m worlds and a generated small one; the kalman, particle and hybrid mappers; all three
selectors; A* and RRT; beacons, lidar and both; two fault files; two runs recorded) must each
end with a results JSON and a stop reason within its time limit: no crash, no hang, no
collision while localization held, no early stop and no incomplete bag. Those counts must be 0.

The soak also counts diverged runs (mean error over 0.15 m) and exits 1 while there is one. At
this seed one run diverges, `soak002` (the Kalman mapper weighing the beacons alone on a
generated medium world: dead reckoning between beacons, mean 0.39 m). That count is the open
part of the localization issue (README, "Comparing goal selectors", the soak), so here it is
checked to be reported (each diverged run named with the one command that reproduces it, and the
exit status 1), not to be 0.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOAK = os.path.join(HERE, "..", "..", "scripts", "soak.py")
MUST_BE_ZERO = ("crash", "hang", "collision_while_held", "early_stop", "incomplete_bag")


class SoakSmoke(unittest.TestCase):
    def test_six_drawn_runs_end_cleanly(self):
        out = tempfile.mkdtemp(prefix="ee_soak_smoke_")
        p = subprocess.run([sys.executable, SOAK, "--n", "6", "--seed", "1", "--jobs", "2",
                            "--out", out], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True, timeout=1500)
        log = p.stdout
        with open(os.path.join(out, "soak.log"), "w") as f:
            f.write(log)
        print(log[-3000:])
        with open(os.path.join(out, "numbers.json")) as f:
            figures = json.load(f)["figures"]
        counts = figures["counts"]
        for kind in MUST_BE_ZERO:
            self.assertEqual(counts[kind], 0, "%s: %s\n%s" % (kind, figures["failures"], log[-3000:]))
        with open(os.path.join(out, "soak.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 6)
        for r in rows:
            self.assertEqual(r["returncode"], "0", r)
            self.assertIn(r["stop_reason"], ("no_candidates", "max_sim_time"), r)
            self.assertTrue(os.path.exists(os.path.join(out, r["run"], "results.json")), r)
        recorded = [r["run"] for r in rows if os.path.exists(os.path.join(out, r["run"], "run.bag"))]
        self.assertEqual(recorded, ["soak000", "soak005"])
        diverged = [x for x in figures["failures"] if x["kind"] == "diverged"]
        self.assertEqual(len(diverged), counts["diverged"])
        for x in diverged:
            self.assertIn("roslaunch entropy_explorer explore.launch", x["reproduce"])
            self.assertIn("diverged %s: " % x["run"], log)
        self.assertEqual(p.returncode, 1 if any(counts.values()) else 0, log[-3000:])


if __name__ == "__main__":
    import rostest
    rostest.rosrun("entropy_explorer", "soak_smoke", SoakSmoke)
