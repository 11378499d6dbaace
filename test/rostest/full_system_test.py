#!/usr/bin/env python3
"""The full system end to end, each run a separate `roslaunch explore.launch` on its own master:

- on `default` the robot explores by itself to >= 95 % coverage of the reachable free area with
  zero collisions, within the sim-time bound below;
- the same seed twice gives the same results JSON (all keys but the wall-clock ones);
- bad launch arguments (unknown world, unknown variant name) fail fast, naming the argument;
- a metrics nodelet that loads seconds after the others still sees every step (step 0 waits
  for it), so a loaded machine cannot cut the start off the results.

Sim-time bound: the default world has ~240 m^2 of reachable floor; the LiDAR sweeps a 10 m wide
band, so covering it needs ~25-40 m of travel plus the detours through doorways between rooms,
about 150 m at worst. At the 1 m/s speed limit that is 150 s; the bound is 4x that (600 s) for
goal timeouts, blacklisting and the PD controller slowing down at waypoints.
"""
import json
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import ee_runs  # noqa: E402

MAX_SIM_TIME_S = 600.0
WALL_KEYS = {"wall_time_s", "real_time_factor", "planning_time_ms"}


# explore.launch on a private master, waited for: (returncode, output); -1 = timed out.
launch = ee_runs.launch_and_wait


def strip_wall(d):
    return {k: v for k, v in d.items() if k not in WALL_KEYS}


class FullSystem(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ee_full_system_")
        cls.results = []
        for run in ("a", "b"):
            path = os.path.join(cls.tmp, "%s.json" % run)
            code, out = launch(["world:=default", "seed:=1", "results:=" + path,
                                "max_sim_time:=%g" % MAX_SIM_TIME_S], timeout_s=900)
            with open(os.path.join(cls.tmp, "%s.log" % run), "w") as f:
                f.write(out)
            data = None
            if os.path.exists(path):
                with open(path) as f:
                    data = json.load(f)
            cls.results.append((code, out, data))

    def test_explores_default_to_95_percent_without_collisions(self):
        code, out, data = self.results[0]
        self.assertIsNotNone(data, "no results JSON was written; launch output tail:\n" + out[-3000:])
        print("results: %s" % json.dumps(data, sort_keys=True))
        self.assertGreaterEqual(data["coverage"], 0.95, data)
        self.assertEqual(data["collisions"], 0, data)
        self.assertTrue(data["stop_reason"], data)
        self.assertLessEqual(data["sim_time_s"], MAX_SIM_TIME_S + 1.0)
        t95 = data["time_to_coverage_s"]["0.95"]
        self.assertIsNotNone(t95)
        self.assertLessEqual(t95, MAX_SIM_TIME_S)

    def test_same_seed_gives_the_same_results(self):
        (_, _, a), (_, _, b) = self.results
        self.assertIsNotNone(a)
        self.assertIsNotNone(b)
        self.assertEqual(strip_wall(a), strip_wall(b))

    def test_a_late_metrics_nodelet_still_sees_every_step(self):
        # explore.launch and metrics.launch.xml copied, the metrics loader started 4 s late
        # (the others load at once), as on a machine too busy to load it in time.
        package = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
        late = os.path.join(self.tmp, "late")
        os.makedirs(late, exist_ok=True)
        delay = os.path.join(late, "delay.sh")
        with open(delay, "w") as f:
            f.write('#!/bin/bash\nsleep 4\nexec "$@"\n')
        os.chmod(delay, 0o755)
        with open(os.path.join(package, "launch", "include", "metrics.launch.xml")) as f:
            metrics_xml = f.read()
        loader = '<node pkg="nodelet" type="nodelet" name="metrics"'
        self.assertIn(loader, metrics_xml)
        with open(os.path.join(late, "metrics.launch.xml"), "w") as f:
            f.write(metrics_xml.replace(loader, loader.replace("<node", '<node launch-prefix="%s"'
                                                               % delay)))
        with open(os.path.join(package, "launch", "explore.launch")) as f:
            explore_xml = f.read()
        include = "$(find entropy_explorer)/launch/include/metrics.launch.xml"
        self.assertIn(include, explore_xml)
        explore = os.path.join(late, "explore.launch")
        with open(explore, "w") as f:
            f.write(explore_xml.replace(include, os.path.join(late, "metrics.launch.xml")))
        path = os.path.join(late, "late.json")
        args = ["world:=default", "seed:=1", "results:=" + path,
                "max_sim_time:=%g" % MAX_SIM_TIME_S]
        port = ee_runs.free_port()
        code, out = ee_runs.roslaunch(["roslaunch", "-p", str(port), explore] + args, port, 900)
        self.assertTrue(os.path.exists(path), "no results JSON; output tail:\n" + out[-3000:])
        with open(path) as f:
            data = json.load(f)
        _, _, a = self.results[0]
        self.assertIsNotNone(a)
        self.assertEqual(strip_wall(data), strip_wall(a))

    def test_unknown_world_fails_fast_naming_it(self):
        code, out = launch(["world:=no_such_world", "max_sim_time:=5"], timeout_s=120)
        self.assertNotEqual(code, -1, "a bad world must not hang the launch")
        self.assertIn("no_such_world", out)

    def test_unknown_variant_fails_fast_naming_the_argument(self):
        code, out = launch(["goal_selector:=bogus", "max_sim_time:=5"], timeout_s=120)
        self.assertNotEqual(code, -1, "a bad variant must not hang the launch")
        self.assertIn("goal_selector", out)
        self.assertIn("bogus", out)
        self.assertIn("entropy, frontier, entropy_gain", out)  # the allowed values

    def test_missing_exploration_params_file_fails_fast_naming_it(self):
        missing = os.path.join(self.tmp, "no_such_params.yaml")
        code, out = launch(["exploration_params:=" + missing, "max_sim_time:=5"], timeout_s=120)
        self.assertNotEqual(code, -1, "a missing parameter file must not hang the launch")
        self.assertNotEqual(code, 0)
        self.assertIn(missing, out)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("entropy_explorer", "full_system", FullSystem)
