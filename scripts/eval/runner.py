"""Runs explore.launch variants, each `roslaunch -p PORT` on its own free loopback master
(ee_runs.roslaunch, as scripts/run.sh does), at most `jobs` at a time, and collects the results
JSON, bag and map."""
import concurrent.futures
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import ee_runs  # noqa: E402


class RunSpec:
    """One roslaunch of explore.launch. `args` are its launch arguments (name -> value); the
    runner adds results:=, and record:= / save_map:= when asked."""

    def __init__(self, name, args, record=True, save_map=False, timeout_s=600):
        self.name = name
        self.args = dict(args)
        self.record = record
        self.save_map = save_map
        self.timeout_s = timeout_s
        # Filled by run():
        self.dir = None
        self.results = None
        self.returncode = None
        self.wall_s = None

    @property
    def results_path(self):
        return os.path.join(self.dir, "results.json")

    @property
    def bag_path(self):
        return os.path.join(self.dir, "run.bag")

    @property
    def map_yaml(self):
        return os.path.join(self.dir, "map.yaml")

    def command(self, port):
        args = dict(self.args, results=self.results_path)
        # EE_EVAL_EXTRA_ARGS: launch arguments added to every run, e.g. "real_time_factor:=5".
        for item in os.environ.get("EE_EVAL_EXTRA_ARGS", "").split():
            key, _, value = item.partition(":=")
            args[key] = value
        if self.record:
            args["record"] = self.bag_path
        if self.save_map:
            args["save_map"] = os.path.join(self.dir, "map")
        # EE_EVAL_LAUNCH: another launch file with explore.launch's arguments (development).
        launch = os.environ.get("EE_EVAL_LAUNCH")
        target = [launch] if launch else ["entropy_explorer", "explore.launch"]
        return (["roslaunch", "-p", str(port)] + target
                + ["%s:=%s" % (k, v) for k, v in args.items()])


def _load(spec):
    if os.path.exists(spec.results_path):
        with open(spec.results_path) as f:
            results = json.load(f)
        # A run that stopped before its first step, or lost its bag, is a failed run.
        if results.get("steps") and (not spec.record or os.path.exists(spec.bag_path)):
            spec.results = results


def run(spec, out_dir, reuse=False):
    spec.dir = os.path.join(out_dir, spec.name)
    os.makedirs(spec.dir, exist_ok=True)
    if reuse:
        _load(spec)
        if spec.results is not None:
            spec.returncode, spec.wall_s = 0, 0.0
            return spec
    port = ee_runs.free_port()
    start = time.monotonic()
    spec.returncode, _ = ee_runs.roslaunch(spec.command(port), port, spec.timeout_s,
                                           os.path.join(spec.dir, "launch.log"))
    spec.wall_s = time.monotonic() - start
    _load(spec)
    return spec


def run_all(specs, out_dir, jobs=2, log=print, reuse=False):
    """Runs every spec (at most `jobs` at once); returns them in the given order. With `reuse`,
    a run whose folder already holds its results (and bag) is loaded instead of run again."""
    done = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(run, s, out_dir, reuse) for s in specs]
        for future in concurrent.futures.as_completed(futures):
            s = future.result()
            done += 1
            state = "ok" if s.results is not None else "NO RESULTS (exit %s, see %s/launch.log)" % (
                s.returncode, s.dir)
            log("[%d/%d] %-28s %6.1f s wall  %s" % (done, len(specs), s.name, s.wall_s, state))
    return specs
