"""Run `roslaunch entropy_explorer <launch>` variants headless and collect their results JSON.

Every run gets its own ROS master on a free loopback port (`roslaunch -p PORT` with a matching
ROS_MASTER_URI, ROS_HOSTNAME=localhost), as scripts/run.sh does, inside a network namespace of
its own with only loopback (scripts/sealed.sh; EE_SEALED=0 opts out), so runs can go in
parallel, never meet another ROS system and cannot be reached from another machine. Sweeps
(run_all) go through GNU parallel. The environment must already have the workspace sourced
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
import json
import os
import shlex
import socket
import subprocess
import sys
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


def package_config(name):
    """config/<name> of this package (the file the launch files load), parsed YAML."""
    import yaml
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config", name)) as f:
        return yaml.safe_load(f)


# The topics explore.launch publishes once per step: the simulator's (every step up to the last),
# and the ring's, which for the last step may be cut off by the shutdown (recording.test, soak).
SIMULATOR_PER_STEP = ["/clock", "/scan", "/beacons/observed", "/odom", "/ground_truth",
                      "/simulator/status"]
RING_PER_STEP = ["/pose", "/beacons/map", "/localization/status", "/mapping/step",
                 "/exploration/goal", "/exploration/status", "/plan", "/planner/status",
                 "/cmd_vel_stamped", "/metrics"]


def step_clock_ns():
    """(start, dt) of the simulator's step clock in integer ns: step k is stamped start + k dt
    (start_time_s and dt_s of config/simulator.yaml)."""
    simulator = package_config("simulator.yaml")
    return int(round(simulator["start_time_s"] * 1e9)), int(round(simulator["dt_s"] * 1e9))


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


def _reuse(run):
    """Loads `run`'s results when its folder already holds usable ones; True then."""
    results = load_json(run.results_path)
    if not run.usable(results):
        return False
    run.results = results
    run.reused = True
    run.returncode = 0
    run.wall_s = results.get("wall_time_s")
    return True


def _job_path(run):
    return os.path.join(run.out_dir, "job.json")


def _status_path(run):
    return os.path.join(run.out_dir, "job_status.json")


def _write_job(run):
    """Writes what the job process needs to start the run (out_dir/job.json). The command is
    roslaunch's with the master port left as {port}. Earlier outcomes stay until the job runs
    (parallel --resume may skip it)."""
    os.makedirs(run.out_dir, exist_ok=True)
    cmd = run.command(0)
    port_index = cmd.index("-p") + 1 if "-p" in cmd else None
    if port_index is not None:
        cmd[port_index] = "{port}"
    job = {"name": run.name, "cmd": cmd, "timeout_s": run.timeout_s,
           "log_path": os.path.abspath(run.log_path),
           "results_path": os.path.abspath(run.results_path),
           "status_path": os.path.abspath(_status_path(run))}
    with open(_job_path(run), "w") as f:
        json.dump(job, f, indent=1)
    return _job_path(run)


def run_job(job_path):
    """The job process of one run (a line of the jobs file): starts it on a free port, waits,
    writes {"returncode", "wall_s"} next to the job and prints one line for the sweep's log.
    Returns the run's returncode (-1: timed out)."""
    with open(job_path) as f:
        job = json.load(f)
    for path in (job["results_path"], job["status_path"]):
        if os.path.exists(path):
            os.remove(path)
    port = free_port()
    cmd = [str(port) if c == "{port}" else c for c in job["cmd"]]
    start = time.monotonic()
    returncode, _ = roslaunch(cmd, port, job["timeout_s"], job["log_path"])
    wall_s = time.monotonic() - start
    with open(job["status_path"], "w") as f:
        json.dump({"returncode": returncode, "wall_s": wall_s}, f)
    d = load_json(job["results_path"])
    if d is None:
        state = "NO RESULTS (exit %s, see %s)" % (returncode, job["log_path"])
    else:
        state = "%s at %.1f s sim, coverage %.3f" % (
            d.get("stop_reason"), d.get("sim_time_s") or 0.0, d.get("coverage") or 0.0)
    print("%-32s %6.1f s wall  %s" % (job["name"], wall_s, state), flush=True)
    return returncode


def _collect(run):
    status = load_json(_status_path(run)) or {}
    run.returncode = status.get("returncode")
    run.wall_s = status.get("wall_s")
    results = load_json(run.results_path)
    run.results = results if run.usable(results) else None


def run_one(run, reuse=False):
    """Runs `run` (blocking) in this process and fills returncode, wall_s, results. Returns
    `run`."""
    if reuse and _reuse(run):
        return run
    run_job(_write_job(run))
    _collect(run)
    return run


def run_all(runs, jobs=2, reuse=False, log=print, batch_dir=None):
    """Runs every Run through GNU parallel, at most `jobs` at once, and returns them in the given
    order. The jobs file batch_dir/jobs.txt has one command per run (`python3 ee_runs.py job
    OUT/job.json`); parallel keeps batch_dir/joblog. batch_dir defaults to the runs' common
    parent folder. PARALLEL_ARGS (environment) is added to parallel's command line, e.g.
    '--resume' (with the same jobs file: only the runs the joblog does not list) or
    '--sshloginfile hosts.txt' (other machines with the same checkout at the same path, built,
    and this folder shared). With `reuse`, a run whose folder already holds usable results is
    loaded instead and left out of the jobs file. One line per finished run goes to `log`."""
    todo = [r for r in runs if not (reuse and _reuse(r))]
    if log:
        for r in runs:
            if r.reused:
                log("[reused] %-32s %s at %.1f s sim, coverage %.3f" % (
                    r.name, r.results.get("stop_reason"), r.results.get("sim_time_s") or 0.0,
                    r.results.get("coverage") or 0.0))
    if not todo:
        return runs
    if batch_dir is None:
        batch_dir = os.path.commonpath([os.path.dirname(os.path.abspath(r.out_dir)) for r in todo])
    os.makedirs(batch_dir, exist_ok=True)
    jobs_path = os.path.join(batch_dir, "jobs.txt")
    me = os.path.abspath(__file__)
    with open(jobs_path, "w") as f:
        for r in todo:
            f.write(" ".join(shlex.quote(a) for a in ["/usr/bin/python3", me, "job",
                                                       os.path.abspath(_write_job(r))]) + "\n")
    cmd = (["parallel", "--joblog", os.path.join(batch_dir, "joblog"), "-j", str(max(1, jobs)),
            "--line-buffer"] + shlex.split(os.environ.get("PARALLEL_ARGS", "")))
    done = 0
    with open(jobs_path) as jobs_file:
        p = subprocess.Popen(cmd, stdin=jobs_file, stdout=subprocess.PIPE, text=True)
        for line in p.stdout:
            done += 1
            if log:
                log("[%d/%d] %s" % (done, len(todo), line.rstrip("\n")))
        p.wait()
    for r in todo:
        _collect(r)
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


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "job":
        sys.exit(0 if run_job(sys.argv[2]) == 0 else 1)
    sys.stderr.write("usage: ee_runs.py job OUT/job.json (a line of a sweep's jobs file)\n")
    sys.exit(2)
