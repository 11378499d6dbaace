"""explore.launch variants for `make evaluate`: ee_runs.Run with a bag (record:=) and a saved
map (save_map:=) per run, each `roslaunch -p PORT` on its own free loopback master, at most
`jobs` at a time."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import ee_runs  # noqa: E402


class RunSpec(ee_runs.Run):
    """One roslaunch of explore.launch. `args` are its launch arguments (name -> value); the
    runner adds results:=, and record:= / save_map:= when asked. Its folder (`dir`) is set by
    run_all."""

    def __init__(self, name, args, record=True, save_map=False, timeout_s=600):
        super().__init__(name, args, out_dir=None, timeout_s=timeout_s)
        self.record = record
        self.save_map = save_map

    @property
    def dir(self):
        return self.out_dir

    @property
    def bag_path(self):
        return os.path.join(self.dir, "run.bag")

    @property
    def map_yaml(self):
        return os.path.join(self.dir, "map.yaml")

    def launch_args(self):
        args = super().launch_args()
        # EE_EVAL_EXTRA_ARGS: launch arguments added to every run, e.g. "real_time_factor:=5".
        for item in os.environ.get("EE_EVAL_EXTRA_ARGS", "").split():
            key, _, value = item.partition(":=")
            args[key] = value
        if self.record:
            args["record"] = self.bag_path
        if self.save_map:
            args["save_map"] = os.path.join(self.dir, "map")
        return args

    def launch_target(self):
        # EE_EVAL_LAUNCH: another launch file with explore.launch's arguments (development).
        launch = os.environ.get("EE_EVAL_LAUNCH")
        return [launch] if launch else super().launch_target()

    def usable(self, results):
        # A run that stopped before its first step, or lost its bag, is a failed run.
        return bool(results and results.get("steps")
                    and (not self.record or os.path.exists(self.bag_path)))


def run_all(specs, out_dir, jobs=2, log=print, reuse=False):
    """Runs every spec in out_dir/<name> (at most `jobs` at once); returns them in the given
    order. With `reuse`, a run whose folder already holds its results (and bag) is loaded
    instead of run again."""
    for s in specs:
        s.out_dir = os.path.join(out_dir, s.name)
    return ee_runs.run_all(specs, jobs=jobs, reuse=reuse, log=log)
