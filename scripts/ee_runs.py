"""Run `roslaunch entropy_explorer <launch>` variants headless and collect their results JSON.

Every run gets its own ROS master on a free loopback port (`roslaunch -p PORT` with a matching
ROS_MASTER_URI, ROS_HOSTNAME=localhost), as scripts/run.sh does, inside a network namespace of
its own with only loopback (scripts/sealed.sh; EE_SEALED=0 opts out), so runs can go in parallel,
never meet another ROS system and cannot be reached from another machine. The environment must already have the workspace sourced
(`source <ws>/devel/setup.bash`), so that roslaunch and rosrun find the package.

    import ee_runs
    world = ee_runs.generate_world(seed=1, out_path="runs/x/worlds/generated_1.yaml")
    runs = [ee_runs.Run("default-entropy-s1", {"world": "default", "seed": 1,
                                               "goal_selector": "entropy"}, "runs/x/default-entropy-s1")]
    for r in ee_runs.run_all(runs, jobs=2):
        print(r.name, r.returncode, r.wall_s, r.results and r.results["stop_reason"])
    rows = [ee_runs.flatten(r.results) for r in runs if r.results]

Run(name, args, out_dir, launch="explore.launch", timeout_s=900): `args` are launch arguments
(name -> value); `results:=<out_dir>/results.json` is added; the launch output goes to
<out_dir>/launch.log. After run_one / run_all: returncode (-1 on timeout), wall_s, results
(the parsed JSON, or None when none was written or `usable` refuses it). A run whose
results.json already exists (and is usable) is not run again when `reuse=True` (resuming an
interrupted batch). Subclasses may override `launch_args`, `launch_target` and `usable`
(scripts/eval/runner.py).
"""
import concurrent.futures
import json
import os
import socket
import subprocess
import time


class Run:
    def __init__(self, name, args, out_dir, launch="explore.launch", timeout_s=900):
        self.name = name
        self.args = dict(args)
        self.out_dir = out_dir
        self.launch = launch
        self.timeout_s = timeout_s
        self.returncode = None
        self.wall_s = None
        self.results = None
        self.reused = False

    @property
    def results_path(self):
        return os.path.join(self.out_dir, "results.json")

    @property
    def log_path(self):
        return os.path.join(self.out_dir, "launch.log")

    def launch_args(self):
        """The launch arguments (name -> value) of the run: `args` and results:=."""
        return dict(self.args, results=os.path.abspath(self.results_path))

    def launch_target(self):
        """What roslaunch starts: [package, launch file] (or [path])."""
        return ["entropy_explorer", self.launch]

    def command(self, port):
        return (["roslaunch", "-p", str(port)] + self.launch_target()
                + ["%s:=%s" % (k, v) for k, v in self.launch_args().items()])

    def usable(self, results):
        """Whether a parsed results JSON counts as this run's outcome."""
        return results is not None


def free_port():
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def ros_env(port):
    """os.environ for a private master on `port`: loopback only, Debian's /usr/bin first."""
    env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port, ROS_HOSTNAME="localhost",
               PYTHONDONTWRITEBYTECODE="1")
    env["PATH"] = "/usr/bin:/bin:" + env.get("PATH", "")
    env.pop("ROS_IP", None)
    return env


SEALED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "sealed.sh")
# roslaunch's words when another process took the master's port between free_port() and the
# bind (possible only when runs are not sealed in namespaces of their own).
PORT_CLASH = "is already in use"
PORT_CLASH_RETRIES = 3


def sealing():
    """What a run started here gets: "sealed-root", "sealed-user" (its own network namespace with
    only loopback, scripts/sealed.sh) or "unsealed" (EE_SEALED=0, or namespaces not allowed)."""
    return subprocess.run([SEALED, "--mode"], stdout=subprocess.PIPE, env=ros_env(0),
                          check=True).stdout.decode().strip()


def roslaunch(cmd, port, timeout_s, log_path=None):
    """Runs the command `cmd` (a roslaunch with `-p port`) with ros_env(port), in a network
    namespace of its own (scripts/sealed.sh), until it ends or `timeout_s` wall seconds pass.
    A run that lost its port to another process (unsealed only) is started again on a new
    port, up to PORT_CLASH_RETRIES times. With `log_path` its output goes to that file (after the
    command line) and (returncode, None) is returned, else (returncode, output text).
    returncode -1 = timed out."""
    for _ in range(PORT_CLASH_RETRIES):
        returncode, text = _roslaunch_once(cmd, port, timeout_s, log_path)
        if log_path is not None:
            with open(log_path, errors="replace") as f:
                text_seen = f.read()
        else:
            text_seen = text
        if returncode == 0 or PORT_CLASH not in (text_seen or ""):
            break
        new_port = free_port()
        cmd = [str(new_port) if c == str(port) else c for c in cmd]
        port = new_port
    return returncode, text


def _roslaunch_once(cmd, port, timeout_s, log_path):
    cmd = [SEALED] + list(cmd)
    note = "\n[timed out after %g s wall]\n" % timeout_s
    if log_path is None:
        try:
            p = subprocess.run(cmd, env=ros_env(port), stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, timeout=timeout_s)
            return p.returncode, p.stdout.decode(errors="replace")
        except subprocess.TimeoutExpired as e:
            return -1, (e.stdout or b"").decode(errors="replace") + note
    with open(log_path, "w") as log:
        log.write(" ".join(cmd) + "\n")
        log.flush()
        try:
            return subprocess.run(cmd, env=ros_env(port), stdout=log, stderr=subprocess.STDOUT,
                                  timeout=timeout_s).returncode, None
        except subprocess.TimeoutExpired:
            log.write(note)
            return -1, None


def launch_and_wait(launch_args, timeout_s, launch="explore.launch"):
    """`roslaunch entropy_explorer <launch> <launch_args...>` (strings "name:=value") on a
    private master, waited for: (returncode, output text); -1 when it ran past `timeout_s`."""
    port = free_port()
    cmd = ["roslaunch", "-p", str(port), "entropy_explorer", launch] + list(launch_args)
    return roslaunch(cmd, port, timeout_s)


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def run_one(run, reuse=False):
    """Runs `run` (blocking) and fills returncode, wall_s, results. Returns `run`."""
    os.makedirs(run.out_dir, exist_ok=True)
    if reuse:
        run.results = load_json(run.results_path)
        if not run.usable(run.results):
            run.results = None
        if run.results is not None:
            run.reused = True
            run.returncode = 0
            run.wall_s = run.results.get("wall_time_s")
            return run
    if os.path.exists(run.results_path):
        os.remove(run.results_path)
    port = free_port()
    start = time.monotonic()
    run.returncode, _ = roslaunch(run.command(port), port, run.timeout_s, run.log_path)
    run.wall_s = time.monotonic() - start
    results = load_json(run.results_path)
    run.results = results if run.usable(results) else None
    return run


def run_all(runs, jobs=2, reuse=False, log=print):
    """Runs every Run, at most `jobs` at once, logging one line per finished run; returns them
    in the given order."""
    done = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [pool.submit(run_one, r, reuse) for r in runs]
        for future in concurrent.futures.as_completed(futures):
            r = future.result()
            done += 1
            if r.results is None:
                state = "NO RESULTS (exit %s, see %s)" % (r.returncode, r.log_path)
            else:
                d = r.results
                state = "%s at %.1f s sim, coverage %.3f%s" % (
                    d.get("stop_reason"), d.get("sim_time_s") or 0.0, d.get("coverage") or 0.0,
                    " (reused)" if r.reused else "")
            if log:
                log("[%d/%d] %-32s %6.1f s wall  %s" % (done, len(runs), r.name, r.wall_s or 0.0,
                                                      state))
    return runs


def generate_world(seed, out_path, extra_args=()):
    """`rosrun entropy_explorer generate_world --seed SEED --out OUT_PATH [extra_args]`; the
    generator is deterministic, so the same seed gives the same file. Returns the absolute path;
    raises RuntimeError with the tool's output when it fails."""
    out_path = os.path.abspath(out_path)
    os.makedirs(os.path.dirname(out_path), exist_ok=True)
    cmd = (["rosrun", "entropy_explorer", "generate_world", "--seed", str(seed)]
           + list(extra_args) + ["--out", out_path])
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       env=dict(os.environ, PATH="/usr/bin:/bin:" + os.environ.get("PATH", "")))
    if p.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), p.returncode,
                                                   p.stdout.decode(errors="replace")))
    return out_path


def flatten(results, prefix=""):
    """The results JSON as one flat dict (nested keys joined by '.'), e.g. for a CSV row:
    {"time_to_coverage_s": {"0.95": 101}} -> {"time_to_coverage_s.0.95": 101}."""
    row = {}
    for key, value in results.items():
        name = prefix + key
        if isinstance(value, dict):
            row.update(flatten(value, name + "."))
        else:
            row[name] = value
    return row
