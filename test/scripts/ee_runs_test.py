#!/usr/bin/env python3
"""The sweep harness (scripts/ee_runs.py) on GNU parallel, with stand-in runs (a Python command
that writes a results JSON, or fails without one) instead of roslaunch: the jobs file has one
line per run, parallel's joblog one entry per job, every run's outcome is collected in order;
reuse reruns only the runs without results; PARALLEL_ARGS reaches parallel (--resume-failed
reruns only the failed job). No ROS master."""
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import ee_runs  # noqa: E402

# argv: results path, "fail" or "ok", a file that counts executions (one line per run)
STAND_IN = r'''
import json, sys
results, outcome, count = sys.argv[1:4]
with open(count, "a") as f:
    f.write(results + "\n")
if outcome == "fail":
    sys.exit(1)
with open(results, "w") as f:
    json.dump({"stop_reason": "no_candidates", "sim_time_s": 12.5, "coverage": 0.75}, f)
'''


class StandIn(ee_runs.Run):
    def __init__(self, name, out_dir, count_path, fail=False):
        super().__init__(name, {}, out_dir, timeout_s=60)
        self.count_path = count_path
        self.fail = fail

    def command(self, port):
        return ["/usr/bin/python3", "-c", STAND_IN, os.path.abspath(self.results_path),
                "fail" if self.fail else "ok", self.count_path]


class Harness(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.count = os.path.join(self.dir, "count.txt")
        self.old_args = os.environ.pop("PARALLEL_ARGS", None)

    def tearDown(self):
        if self.old_args is not None:
            os.environ["PARALLEL_ARGS"] = self.old_args
        self.tmp.cleanup()

    def runs(self, fail=()):
        return [StandIn(n, os.path.join(self.dir, n), self.count, fail=n in fail)
                for n in ("a", "b", "c")]

    def executions(self):
        with open(self.count) as f:
            return sorted(os.path.basename(os.path.dirname(l.strip())) for l in f)

    def test_one_job_per_run_and_every_outcome_collected(self):
        lines = []
        runs = ee_runs.run_all(self.runs(fail=("b",)), jobs=2, log=lines.append)
        with open(os.path.join(self.dir, "jobs.txt")) as f:
            jobs = f.read().splitlines()
        self.assertEqual(len(jobs), 3)
        for r, job in zip(runs, jobs):
            self.assertIn(" job ", job)
            self.assertIn(os.path.join(r.out_dir, "job.json"), job)
        with open(os.path.join(self.dir, "joblog")) as f:
            self.assertEqual(len(f.read().splitlines()), 1 + 3)  # header + one per job
        self.assertEqual([r.name for r in runs], ["a", "b", "c"])
        self.assertEqual([r.returncode for r in runs], [0, 1, 0])
        self.assertEqual(runs[0].results["coverage"], 0.75)
        self.assertIsNone(runs[1].results)
        self.assertTrue(all(r.wall_s is not None and r.wall_s >= 0 for r in runs))
        self.assertEqual(sorted(l.split("]")[0] + "]" for l in lines), ["[1/3]", "[2/3]", "[3/3]"])
        self.assertTrue(any("NO RESULTS" in l and " b " in l + " " for l in lines), lines)
        self.assertEqual(self.executions(), ["a", "b", "c"])

    def test_reuse_runs_only_the_runs_without_results(self):
        ee_runs.run_all(self.runs(fail=("b",)), jobs=2, log=None)
        again = ee_runs.run_all(self.runs(), jobs=2, reuse=True, log=None)
        self.assertEqual(self.executions(), ["a", "b", "b", "c"])
        self.assertEqual([r.reused for r in again], [True, False, True])
        self.assertTrue(all(r.results for r in again))
        with open(os.path.join(self.dir, "jobs.txt")) as f:
            self.assertEqual(len(f.read().splitlines()), 1)

    def test_parallel_args_reach_parallel(self):
        ee_runs.run_all(self.runs(fail=("b",)), jobs=2, log=None)
        os.environ["PARALLEL_ARGS"] = "--resume-failed"
        # the same jobs file; parallel reruns only the job its joblog says failed
        again = ee_runs.run_all(self.runs(), jobs=2, log=None)
        self.assertEqual(self.executions(), ["a", "b", "b", "c"])
        self.assertTrue(all(r.results for r in again))  # the others' results were kept

    def test_job_entry_point_usage(self):
        import subprocess
        p = subprocess.run(["/usr/bin/python3", ee_runs.__file__], stderr=subprocess.PIPE)
        self.assertEqual(p.returncode, 2)
        self.assertIn("usage", p.stderr.decode())


if __name__ == "__main__":
    import rosunit
    # --gtest_output=xml:PATH (from CMakeLists.txt) names the result file.
    rosunit.unitrun("entropy_explorer", "ee_runs", "__main__")
