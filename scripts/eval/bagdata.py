"""Per-step series from a recorded run, read with Debian's rosbag module. Topics are matched by
name with or without the leading slash, so any recorder's bag works."""
import math
import os

import numpy as np
import rosbag

DT_S = 0.1  # the simulator's step (config/simulator.yaml); time of step k is k * DT_S, as in
            # the results JSON

METRIC_FIELDS = ("localization_error_m", "odometry_error_m", "beacon_mse_m2", "beacons_mapped",
                 "normalized_entropy", "coverage", "path_length_m", "cross_track_error_m",
                 "collisions")


def _reader(path, names):
    wanted = set(names)
    bag = rosbag.Bag(path)
    return bag, bag.read_messages(connection_filter=lambda topic, *_: topic.lstrip("/") in wanted)


_CACHE = {}


def read_run(path, positions=False):
    """Cached _read_run(): the experiments and the consistency check read the same bags."""
    key = (os.path.abspath(path), positions)
    if key not in _CACHE:
        if (key[0], True) in _CACHE:
            return _CACHE[(key[0], True)]
        _CACHE[key] = _read_run(path, positions)
    return _CACHE[key]


def _read_run(path, positions=False):
    """{"step": array, "t": array (s), <metric field>: array, "count": {topic: n}} from the
    `metrics` topic (one message per step, by step number; a repeated step keeps the last), and
    with `positions` also "truth", "pose", "odom": {step: (x, y)} from ground_truth, pose, odom."""
    topics = ["metrics"] + (["ground_truth", "pose", "odom"] if positions else [])
    by_step = {}
    tracks = {"ground_truth": {}, "pose": {}, "odom": {}}
    count = {}
    bag, messages = _reader(path, topics)
    with bag:
        for topic, msg, _ in messages:
            name = topic.lstrip("/")
            count[name] = count.get(name, 0) + 1
            if name == "metrics":
                by_step[int(msg.step)] = msg
            else:
                step = int(round((msg.header.stamp.to_sec() - 1.0) / DT_S))
                p = msg.pose.pose.position
                tracks[name][step] = (p.x, p.y)
    steps = sorted(by_step)
    out = {"step": np.array(steps, dtype=np.int64), "t": np.array(steps) * DT_S, "count": count}
    for field in METRIC_FIELDS:
        out[field] = np.array([float(getattr(by_step[s], field)) for s in steps])
    if positions:
        out["truth"], out["pose"], out["odom"] = tracks["ground_truth"], tracks["pose"], tracks["odom"]
    return out


def entropy_from_maps(path):
    """Normalised entropy (mean H / ln 2, unknown = 1) of every `map` (OccupancyGrid) message,
    for bags without a metrics topic (e.g. a teleop run): (t in s from the first map, values)."""
    times, values = [], []
    bag, messages = _reader(path, ["map"])
    with bag:
        for _, msg, _ in messages:
            data = np.array(msg.data, dtype=np.int8).astype(np.float64)
            p = np.where(data < 0, 0.5, np.clip(data / 100.0, 0.0, 1.0))
            with np.errstate(divide="ignore", invalid="ignore"):
                h = -(p * np.log(p) + (1 - p) * np.log(1 - p))
            h = np.nan_to_num(h, nan=0.0)
            times.append(msg.header.stamp.to_sec())
            values.append(float(h.mean() / math.log(2.0)) if h.size else float("nan"))
    if times:
        times = [t - times[0] for t in times]
    return np.array(times), np.array(values)


DRIVER_TOPIC = "teleop/driver"  # std_msgs/String, written by scripts/make_teleop_bag.py


def check_series_bag(path):
    """Why the bag at `path` cannot give an entropy curve (missing, not a bag, neither `metrics`
    nor `map` messages), or None when it can."""
    if not os.path.isfile(path):
        return "no such file: %s" % path
    try:
        bag = rosbag.Bag(path)
    except (rosbag.ROSBagException, OSError, ValueError) as e:
        return "%s is not a readable bag: %s" % (path, e)
    with bag:
        counts = {t.lstrip("/"): i.message_count for t, i in bag.get_type_and_topic_info().topics.items()}
    if not (counts.get("metrics") or counts.get("map")):
        return "%s has no metrics and no map messages (topics: %s)" % (
            path, ", ".join(sorted(counts)) or "none")
    return None


def driver(path):
    """The bag's teleop/driver text (who drove it, and from which plan), or None."""
    bag, messages = _reader(path, [DRIVER_TOPIC])
    with bag:
        for _, msg, _ in messages:
            return msg.data
    return None


def time_to_level(t, values, level):
    """The first time at which `values` reaches `level` (as the results JSON's
    time_to_coverage_s), or None."""
    for ti, v in zip(t, values):
        if v >= level:
            return float(ti)
    return None


def value_at(t, values, time_s):
    """The last value at or before `time_s` (the final one of a series that ended sooner)."""
    out = None
    for ti, v in zip(t, values):
        if ti > time_s + 1e-9:
            break
        out = float(v)
    return out


def read_pgm(path):
    """A binary (P5) or ASCII (P2) PGM as a uint8 array, row 0 = the image's top."""
    with open(path, "rb") as f:
        data = f.read()
    tokens, i = [], 0
    while len(tokens) < 4:
        while data[i:i + 1].isspace():
            i += 1
        if data[i:i + 1] == b"#":
            i = data.index(b"\n", i) + 1
            continue
        j = i
        while not data[j:j + 1].isspace():
            j += 1
        tokens.append(data[i:j])
        i = j
    magic, width, height = tokens[0], int(tokens[1]), int(tokens[2])
    if magic == b"P5":
        return np.frombuffer(data[i + 1:i + 1 + width * height], dtype=np.uint8).reshape(height, width)
    return np.array(data[i:].split(), dtype=np.uint8).reshape(height, width)


def read_route(path):
    """What a route run drove, from its bag: {"plan": [(x, y), ...] of the first `plan` message
    (the route follower publishes its path once), "plans": number of `plan` messages,
    "command_step": array of steps of `cmd_vel_stamped`, "speed": array of |u| (m/s) per step}.
    A repeated step (the watchdog's re-send) keeps the last command."""
    plan, plans, commands = None, 0, {}
    bag, messages = _reader(path, ["plan", "cmd_vel_stamped"])
    with bag:
        for topic, msg, _ in messages:
            if topic.lstrip("/") == "plan":
                plans += 1
                if plan is None:
                    plan = [(p.pose.position.x, p.pose.position.y) for p in msg.poses]
            else:
                step = int(round((msg.header.stamp.to_sec() - 1.0) / DT_S))
                commands[step] = math.hypot(msg.twist.linear.x, msg.twist.linear.y)
    steps = sorted(commands)
    return {"plan": plan or [], "plans": plans, "command_step": np.array(steps, dtype=np.int64),
            "speed": np.array([commands[s] for s in steps])}


def route_finish_time(route):
    """Mission time of a route run, s: the end of the step of the follower's last non-zero
    command ((step + 1) * DT_S, the step at which the finished follower first stands still),
    when a zero command follows it; None when the run ended still moving (or never moved)."""
    moving = np.nonzero(route["speed"] > 0.0)[0]
    if moving.size == 0 or moving[-1] + 1 >= len(route["speed"]):
        return None
    return (int(route["command_step"][moving[-1]]) + 1) * DT_S
