#!/usr/bin/env python3
"""`make teleop-bag`: a scripted keyboard teleop run, recorded. Drives `make teleop`'s own
keyboard tool (teleop_keyboard) under tmux by sending it the key presses of a fixed plan, while
teleop.launch (the whole stack: simulator, SLAM, mapping, metrics; free-running at wall-clock
pace) records the run with its recorder nodelet (record:=). Nobody drives: the keys come from the
plan file, so the run is a *scripted keyboard teleop*, reproducible from the plan, and is labelled
so in its bag and in `make evaluate`'s experiment C (`--teleop-bag`).

usage: make_teleop_bag.py [--world default] [--seed 0] [--plan FILE] [--out DIR]
                          [--start-at-s 2.0] [--tail-s 5.0] [--repeat-s 0.1]

The plan (default config/teleop/<world>_plan.txt) has one key press per line, `KEY HOLD_S`:

    + 0        # a tap: faster (speed x 1.1)
    d 4.5      # hold d (right, +x) for 4.5 s
    wait 1     # no key for 1 s (the robot stops key_timeout_s after the last key)

KEY is one of w a s d q e z c (up = +y, right = +x, the diagonals), up down left right (the
arrow keys), space or x (stop), + or - (speed), or `wait` (no key). A held key is sent again every
--repeat-s wall seconds, as a terminal's auto-repeat would (so holding + for 0.2 s is two taps);
HOLD_S 0 is one press. Holds are sim seconds on /clock, each from its first press, the first at
--start-at-s; the run ends (max_sim_time) --tail-s after the plan's nominal end. Open loop, like
driving blindfolded: the plant's noise and any stall of this script (a held key's robot runs on
for the teleop's key_timeout_s, 0.6 s) move the robot off the plan's nominal route. `#` starts a comment. A bad line stops the script before anything starts,
naming the file, the line and what is wrong.

Writes DIR (default runs/teleop-<world>-<stamp>/): teleop.bag (the recorder's topics, plus
/teleop/driver: a std_msgs/String naming the driver and the plan), results.json (the metrics
nodelet's, as for an autonomous run), launch.log, teleop_pane.txt (the teleop's terminal) and a
copy of the plan. The whole run is sealed in a network namespace of its own (scripts/sealed.sh).
Exit status 0 when the run recorded its bag and results, 1 when it failed, 2 for bad arguments or
a bad plan."""
import argparse
import datetime
import math
import os
import shutil
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import ee_runs  # noqa: E402

DRIVER = "scripted keyboard teleop"
DRIVER_TOPIC = "/teleop/driver"
# Plan key -> the tmux send-keys arguments that type it into teleop_keyboard's terminal.
KEYS = {k: ["-l", k] for k in "wasdqezcx+-"}
KEYS.update({"up": ["Up"], "down": ["Down"], "left": ["Left"], "right": ["Right"],
             "space": ["-l", " "]})
WAIT = "wait"
KEY_TIMEOUT_S = 0.6  # passed to teleop_keyboard (_key_timeout_s, its default): a held key's repeats
                     # must come sooner


class PlanError(ValueError):
    """A plan file that cannot be played; the message lists every bad line as FILE:LINE: why."""


class Press:
    """One line of a plan: `key` (a KEYS name, or None for `wait`) held for `hold_s` sim s."""

    def __init__(self, key, hold_s, line):
        self.key, self.hold_s, self.line = key, hold_s, line

    def __repr__(self):
        return "Press(%r, %r, line %d)" % (self.key, self.hold_s, self.line)


def parse_plan(text, name="<plan>"):
    """The presses of a plan's text; raises PlanError naming every bad line of `name`."""
    presses, errors = [], []
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        fields = line.split()
        where = "%s:%d: " % (name, number)
        if len(fields) != 2:
            errors.append(where + "expected 'KEY HOLD_S', got %r" % line)
            continue
        key, hold = fields
        if key != WAIT and key not in KEYS:
            errors.append(where + "unknown key %r (keys: %s, %s)" % (key, " ".join(sorted(KEYS)), WAIT))
            continue
        try:
            hold_s = float(hold)
        except ValueError:
            errors.append(where + "HOLD_S must be a number of seconds, got %r" % hold)
            continue
        if not math.isfinite(hold_s) or hold_s < 0.0:
            errors.append(where + "HOLD_S must be finite and >= 0, got %r" % hold)
            continue
        if key == WAIT and hold_s == 0.0:
            errors.append(where + "'wait 0' waits for nothing")
            continue
        presses.append(Press(None if key == WAIT else key, hold_s, number))
    if not errors and not presses:
        errors.append("%s: no key presses (lines 'KEY HOLD_S')" % name)
    if errors:
        raise PlanError("bad teleop plan:\n  " + "\n  ".join(errors))
    return presses


def load_plan(path):
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise PlanError("cannot read the teleop plan %s: %s" % (path, e.strerror or e))
    return parse_plan(text, path)


def duration_s(presses):
    return sum(p.hold_s for p in presses)


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--world", default="default", help="world name or YAML path (default: default)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--plan", help="key plan (default config/teleop/<world>_plan.txt)")
    p.add_argument("--out", help="output folder (default runs/teleop-<world>-<stamp>)")
    p.add_argument("--start-at-s", type=float, default=2.0, help="sim time of the first key (s)")
    p.add_argument("--tail-s", type=float, default=5.0,
                   help="sim s recorded after the plan (it runs late by the stalls and taps)")
    p.add_argument("--repeat-s", type=float, default=0.1,
                   help="wall s between the repeats of a held key (< the teleop's key_timeout_s)")
    a = p.parse_args(argv)
    if a.plan is None:
        a.plan = os.path.join(ROOT, "config", "teleop", "%s_plan.txt" % os.path.splitext(
            os.path.basename(a.world))[0])
    for name in ("start_at_s", "tail_s", "repeat_s"):
        v = getattr(a, name)
        if not math.isfinite(v) or v < 0 or (name == "repeat_s" and v <= 0):
            p.error("--%s must be finite and %s 0, got %g" % (name.replace("_", "-"),
                                                              ">" if name == "repeat_s" else ">=", v))
    if a.repeat_s >= KEY_TIMEOUT_S:
        p.error("--repeat-s must be below the teleop's key timeout (%g s), got %g" % (KEY_TIMEOUT_S, a.repeat_s))
    return a


class Tmux:
    """A tmux server of our own (socket in the run folder) with one session, `teleop`. Keys go
    through one control-mode client (tmux -C) kept open for the run: a send is a line on its
    stdin, not a new tmux process, so a loaded machine delays the keys less."""

    def __init__(self, socket_path, env):
        self.base = ["tmux", "-S", socket_path]
        self.env = env
        self.control = None

    def run(self, *args):
        return subprocess.run(self.base + list(args), env=self.env, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, timeout=10)

    def start(self, command):
        p = self.run("new-session", "-d", "-s", "teleop", "-x", "100", "-y", "20", command)
        if p.returncode != 0:
            raise RuntimeError("tmux new-session failed: %s" % p.stdout.decode(errors="replace"))
        self.control = subprocess.Popen(self.base + ["-C", "attach-session", "-t", "teleop"], env=self.env,
                                        stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                                        stderr=subprocess.DEVNULL, text=True)

    def send(self, key):
        self.control.stdin.write(send_keys_command(key) + "\n")
        self.control.stdin.flush()

    def pane(self):
        return self.run("capture-pane", "-p", "-t", "teleop").stdout.decode(errors="replace")

    def stop(self):
        self.run("send-keys", "-t", "teleop", "C-c")  # the teleop's quit key: a last zero command
        time.sleep(0.5)
        if self.control is not None:
            self.control.stdin.close()
            self.control.wait(timeout=10)
        self.run("kill-server")


def send_keys_command(key):
    """The tmux command that types plan key `key`, e.g. send-keys -t teleop -l -- 'w'."""
    args = KEYS[key]
    if args[0] == "-l":
        return "send-keys -t teleop -l -- '%s'" % args[1]
    return "send-keys -t teleop %s" % args[0]


class SimClock:
    """The latest /clock of the run's master, from a rospy subscriber."""

    def __init__(self):
        import rospy
        from rosgraph_msgs.msg import Clock
        self.now_s = None
        rospy.init_node("teleop_plan", anonymous=True, disable_signals=True)
        self._sub = rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=1)

    def _on_clock(self, msg):
        self.now_s = msg.clock.to_sec()


def wait_until(condition, timeout_s, what, launch):
    deadline = time.monotonic() + timeout_s
    while not condition():
        if launch.poll() is not None:
            raise RuntimeError("teleop.launch ended (exit %d) while waiting for %s" % (launch.returncode, what))
        if time.monotonic() > deadline:
            raise RuntimeError("no %s after %.0f s wall" % (what, timeout_s))
        time.sleep(0.05)


def teleop_connected(master):
    """teleop_keyboard publishes cmd_vel and the nodelet manager (the simulator) subscribes it."""
    try:
        pubs, subs, _ = master.getSystemState()
    except Exception:  # the master is still coming up
        return False
    publishers = dict(pubs).get("/cmd_vel", [])
    subscribers = dict(subs).get("/cmd_vel", [])
    return "/teleop_keyboard" in publishers and "/manager" in subscribers


def play(presses, tmux, clock, start_s, repeat_s, launch, log):
    """Sends the plan's keys from sim time start_s on, each hold timed from its first press, so
    a machine that stalls the script between two keys delays the rest of the plan instead of
    cutting the next hold short. Returns the longest wall time between two sends."""
    begin, last_send, longest = start_s, None, 0.0
    for p in presses:
        begin = max(begin, clock.now_s)
        end = begin + p.hold_s
        log("t = %6.1f s  %-5s for %4.1f s (plan line %d)" % (clock.now_s, p.key or "wait", p.hold_s, p.line))
        while True:
            if launch.poll() is not None:
                raise RuntimeError("teleop.launch ended (exit %d) at sim t = %.1f s, during plan line %d"
                                   % (launch.returncode, clock.now_s, p.line))
            if p.key is not None:
                now = time.monotonic()
                if last_send is not None:
                    longest = max(longest, now - last_send)
                last_send = now
                tmux.send(p.key)
            # Until the next repeat, or the end of the hold if sooner (one wall s per sim s); a
            # tap waits one repeat, so that two taps reach the teleop as two keys.
            time.sleep(repeat_s if p.hold_s == 0 else max(0.0, min(repeat_s, end - clock.now_s)))
            if clock.now_s >= end - 1e-6:
                break
        begin = end
    return longest


def label_bag(bag_path, plan_path, presses):
    """Adds /teleop/driver (std_msgs/String) to the bag, at the time of its first message."""
    import rosbag
    import rospy
    from std_msgs.msg import String
    plan = os.path.abspath(plan_path)
    if plan.startswith(os.path.abspath(ROOT) + os.sep):
        plan = os.path.relpath(plan, ROOT)
    text = "%s: plan %s (%d presses, %.1f s)" % (DRIVER, plan, len(presses), duration_s(presses))
    with rosbag.Bag(bag_path, "a") as bag:
        bag.write(DRIVER_TOPIC, String(data=text), rospy.Time.from_sec(bag.get_start_time()))
    return text


def run(a, presses):
    if shutil.which("tmux") is None:
        raise RuntimeError("tmux is not installed (make deps installs it)")
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    world = os.path.splitext(os.path.basename(a.world))[0]
    out = os.path.abspath(a.out or os.path.join(ROOT, "runs", "teleop-%s-%s" % (world, stamp)))
    os.makedirs(out, exist_ok=True)
    shutil.copy(a.plan, os.path.join(out, "plan.txt"))
    bag, results = os.path.join(out, "teleop.bag"), os.path.join(out, "results.json")
    for path in (bag, results):
        if os.path.exists(path):
            os.remove(path)
    max_sim_time = math.ceil(a.start_at_s + duration_s(presses) + a.tail_s)
    port = ee_runs.free_port()
    env = ee_runs.ros_env(port)
    os.environ.update(env)  # this process's rospy node joins the run's master
    log = lambda m: print("make_teleop_bag: " + m, flush=True)  # noqa: E731
    log("%s of %s (seed %d), plan %s: %d presses, %.1f s; max_sim_time %d s; into %s"
        % (DRIVER, a.world, a.seed, a.plan, len(presses), duration_s(presses), max_sim_time, out))
    tmux = Tmux(os.path.join(out, "tmux.sock"), env)
    # The teleop first: it waits for the master, so it is connected before the simulator starts.
    tmux.start("rosrun entropy_explorer teleop_keyboard _key_timeout_s:=%g" % KEY_TIMEOUT_S)
    cmd = ["roslaunch", "-p", str(port), "entropy_explorer", "teleop.launch", "teleop:=false",
           "rviz:=false", "world:=%s" % a.world, "seed:=%d" % a.seed, "record:=%s" % bag,
           "results:=%s" % results, "max_sim_time:=%d" % max_sim_time]
    with open(os.path.join(out, "launch.log"), "w") as launch_log:
        launch_log.write(" ".join(cmd) + "\n")
        launch_log.flush()
        launch = subprocess.Popen(cmd, env=env, stdout=launch_log, stderr=subprocess.STDOUT)
        try:
            import rosgraph
            master = rosgraph.Master("/make_teleop_bag")
            wait_until(master.is_online, 60, "ROS master", launch)
            clock = SimClock()
            wait_until(lambda: teleop_connected(master), 60, "teleop_keyboard on cmd_vel", launch)
            wait_until(lambda: clock.now_s is not None and clock.now_s >= a.start_at_s, 120,
                       "sim time %.1f s on /clock" % a.start_at_s, launch)
            late = clock.now_s - a.start_at_s
            if late > a.tail_s:
                raise RuntimeError("the simulator was at %.1f s when the teleop was ready, more than "
                                   "--tail-s after --start-at-s: the plan would not fit" % clock.now_s)
            longest = play(presses, tmux, clock, a.start_at_s, a.repeat_s, launch, log)
            log("plan done at t = %.1f s; the run ends at %d s; longest wall time between two key "
                "sends %.2f s (teleop_keyboard stops %.1f s after the last key)"
                % (clock.now_s, max_sim_time, longest, KEY_TIMEOUT_S))
            launch.wait(timeout=a.tail_s + 120)
        finally:
            with open(os.path.join(out, "teleop_pane.txt"), "w") as f:
                f.write(tmux.pane())
            tmux.stop()
            if launch.poll() is None:
                launch.terminate()
                launch.wait(timeout=60)
    if launch.returncode != 0 or not os.path.exists(bag) or not os.path.exists(results):
        raise RuntimeError("teleop.launch exit %d, bag %s, results %s (see %s)" % (
            launch.returncode, "written" if os.path.exists(bag) else "missing",
            "written" if os.path.exists(results) else "missing", os.path.join(out, "launch.log")))
    text = label_bag(bag, a.plan, presses)
    d = ee_runs.load_json(results)
    log("bag %s (%s)" % (bag, text))
    log("results %s: %d steps, coverage %.3f, normalized entropy %.3f, 90 %% coverage at %s s, "
        "%d collisions" % (results, d["steps"], d["coverage"], d["normalized_entropy"]["final"],
                           d["time_to_coverage_s"]["0.9"], d["collisions"]))
    return out


def main(argv):
    a = parse_args(argv)
    try:
        presses = load_plan(a.plan)
    except PlanError as e:
        sys.stderr.write("make_teleop_bag: %s\n" % e)
        return 2
    # The whole session (master, launch, tmux, this script's node) in a network namespace with
    # only loopback, as scripts/run.sh (once: unsealed, sealed.sh runs it as it is).
    if os.environ.get("EE_SEALED_NS") != "1" and os.environ.get("EE_TELEOP_BAG_INNER") != "1":
        os.environ["EE_TELEOP_BAG_INNER"] = "1"
        os.execv(ee_runs.SEALED, [ee_runs.SEALED, "/usr/bin/python3", os.path.abspath(__file__)] + argv)
    try:
        run(a, presses)
    except (RuntimeError, subprocess.TimeoutExpired) as e:
        sys.stderr.write("make_teleop_bag: %s\n" % e)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
