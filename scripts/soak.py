#!/usr/bin/env python3
"""`make soak [N=200] [SEED=1] [SOAK_JOBS=2] [OUT=DIR]`: N explore.launch runs drawn from a seeded
generator, through the sweep harness (GNU parallel, sealed runs), and a summary of what broke.

usage: soak.py [--n 200] [--seed 1] [--jobs 2] [--out DIR] [--dry-run]

Each run draws (random.Random(seed), so the same --seed gives the same runs):
- a world: a shipped one (config/worlds/*.yaml), or a generated one, small (generate_world's
  default size), medium (30 x 30 m, 8 rooms) or building scale (60 x 60 m, 30 rooms, 0.9 m doors,
  30 beacons), put in DIR/worlds/;
- a run seed, and a variant: beacon_mapper, goal_selector, planner, localization_sensors;
- with probability 0.3 a fault file (DIR/faults/<run>.yaml) of one to two faults in the fault
  injection format: a kidnap to the world's start, a beacon blackout, a LiDAR dropout, an odometry
  bias or extra beam noise, at random times within the run.

Paths under the checkout in the summary's commands start with $PWD/: run them from the checkout.
A run is given max_sim_time 600 s (1800 s at building scale) and a wall time limit. The summary
counts, each with the runs and the one command that reproduces each:
- crashes: the launch ended without a results JSON (manager died, refused arguments);
- hangs: the wall time limit was reached;
- collisions while localization held (mean error <= 0.15 m and max <= 0.5 m);
- diverged runs: mean localization error over 0.15 m;
- early stops: `no_candidates` below 95 % coverage;
- incomplete bags: every 5th run (soak000, soak005, ...) is recorded (`record:=`), and its bag
  must hold every step on every per-step topic: the simulator's up to its last status, the
  ring's up to the step before, and `metrics` for every step of the results JSON.
Exit status 1 when any count is not 0, 0 otherwise. DIR/soak.csv has one row per run.
"""
import argparse
import csv
import glob
import os
import random
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ee_runs  # noqa: E402
import provenance  # noqa: E402

SHIPPED = sorted(os.path.splitext(os.path.basename(p))[0]
                 for p in glob.glob(os.path.join(HERE, "..", "config", "worlds", "*.yaml")))
GENERATED = {
    "small": [],
    "medium": ["--size", "30", "30", "--rooms", "8"],
    "building": ["--size", "60", "60", "--rooms", "30", "--door-width", "0.9", "--beacons", "30"],
}
MAPPERS = ["kalman", "particle", "hybrid", "fastslam"]
SELECTORS = ["entropy", "frontier", "entropy_gain"]
PLANNERS = ["astar", "rrt"]
SENSORS = ["both", "beacons", "lidar"]
HELD_MEAN_M, HELD_MAX_M, COVERAGE = 0.15, 0.5, 0.95
FAILURE_KINDS = ("crash", "hang", "collision_while_held", "diverged", "early_stop",
                 "incomplete_bag")
RECORD_EVERY = 5  # by index, not drawn: recording changes no other draw of a seed


def draw_faults(rng, horizon_s, start):
    """One or two faults at random times within the first horizon_s seconds (YAML text)."""
    lines = ["faults:"]
    for _ in range(rng.choice([1, 1, 2])):
        t0 = round(rng.uniform(20.0, max(30.0, 0.6 * horizon_s)), 1)
        t1 = round(t0 + rng.uniform(5.0, 30.0), 1)
        kind = rng.choice(["kidnap", "beacon_blackout", "lidar_dropout", "odometry_bias",
                           "beam_noise"])
        if kind == "kidnap":
            lines.append("  - {kind: kidnap, at_s: %g, to: [%.3f, %.3f]}" % (t0, start[0], start[1]))
        elif kind == "beacon_blackout":
            lines.append("  - {kind: beacon_blackout, from_s: %g, to_s: %g}" % (t0, t1))
        elif kind == "lidar_dropout":
            lines.append("  - {kind: lidar_dropout, from_s: %g, to_s: %g, fraction: %.2f}"
                         % (t0, t1, rng.uniform(0.2, 1.0)))
        elif kind == "odometry_bias":
            lines.append("  - {kind: odometry_bias, from_s: %g, to_s: %g, scale: [%.3f, %.3f], "
                         "offset_mps: [%.3f, %.3f]}" % (t0, t1, rng.uniform(0.95, 1.05),
                                                        rng.uniform(0.95, 1.05),
                                                        rng.uniform(-0.02, 0.02),
                                                        rng.uniform(-0.02, 0.02)))
        else:
            lines.append("  - {kind: beam_noise, from_s: %g, to_s: %g, std_m: %.2f}"
                         % (t0, t1, rng.uniform(0.05, 0.3)))
    return "\n".join(lines) + "\n"


def world_start(path):
    """The `start: [x, y]` of a world YAML (the kidnap target: free by construction)."""
    import yaml
    with open(path) as f:
        return yaml.safe_load(f)["start"]


def draw_runs(n, seed, out):
    """The N runs of the soak: list of (Run, world command or None)."""
    rng = random.Random(seed)
    runs = []
    for i in range(n):
        name = "soak%03d" % i
        kind = rng.choice(["shipped", "shipped", "small", "medium", "building"])
        world_cmd = None
        if kind == "shipped":
            label = rng.choice(SHIPPED)
            world = label
            world_path = os.path.join(HERE, "..", "config", "worlds", label + ".yaml")
        else:
            wseed = rng.randrange(1, 100000)
            label = "%s_%d" % (kind, wseed)
            world_path = os.path.join(out, "worlds", label + ".yaml")
            ee_runs.generate_world(wseed, world_path, GENERATED[kind])
            world = os.path.abspath(world_path)
            world_cmd = " ".join(["rosrun entropy_explorer generate_world --seed", str(wseed)]
                                 + GENERATED[kind] + ["--out", world])
        max_sim = 1800 if kind == "building" else 600
        args = {"world": world, "seed": rng.randrange(0, 1000),
                "beacon_mapper": rng.choice(MAPPERS), "goal_selector": rng.choice(SELECTORS),
                "planner": rng.choice(PLANNERS), "localization_sensors": rng.choice(SENSORS),
                "max_sim_time": max_sim}
        if rng.random() < 0.3:
            path = os.path.abspath(os.path.join(out, "faults", name + ".yaml"))
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(draw_faults(rng, max_sim, world_start(world_path)))
            args["faults"] = path
        if i % RECORD_EVERY == 0:
            args["record"] = os.path.abspath(os.path.join(out, name, "run.bag"))
        run = ee_runs.Run(name, args, os.path.join(out, name), timeout_s=max_sim / 2.0 + 300)
        run.label = label
        runs.append((run, world_cmd))
    return runs


def reproduce(run, world_cmd):
    launch = "roslaunch entropy_explorer explore.launch " + " ".join(
        "%s:=%s" % kv for kv in sorted(run.args.items()))
    return (world_cmd + " && " if world_cmd else "") + launch


def bag_gaps(path, results):
    """What a recorded run's bag lacks: one "topic: N of M steps missing (first at step K)" per
    per-step topic with a gap (empty: complete). The expected steps: the simulator's topics up to
    the bag's last simulator/status, the ring's up to the step before (the shutdown may cut the
    last one off), `metrics` for the results JSON's steps."""
    import rosbag
    start_ns, dt_ns = ee_runs.step_clock_ns()
    steps = {}
    try:
        with rosbag.Bag(path) as bag:
            for topic, msg, _ in bag.read_messages(
                    topics=ee_runs.SIMULATOR_PER_STEP + ee_runs.RING_PER_STEP):
                stamp = msg.clock if topic == "/clock" else msg.header.stamp
                steps.setdefault(topic, set()).add(int(round((stamp.to_nsec() - start_ns) / dt_ns)))
    except (OSError, rosbag.ROSBagException) as e:
        return ["%s: unreadable (%s)" % (path, e)]
    last = max(steps.get("/simulator/status", {-1}))
    gaps = []
    for topic in ee_runs.SIMULATOR_PER_STEP + ee_runs.RING_PER_STEP:
        if topic == "/metrics":
            expected = range(int(results.get("steps") or 0))
        else:
            expected = range(last + 1 if topic in ee_runs.SIMULATOR_PER_STEP else last)
        missing = [k for k in expected if k not in steps.get(topic, set())]
        if missing:
            gaps.append("%s: %d of %d steps missing (first at step %d)"
                        % (topic, len(missing), len(expected), missing[0]))
    return gaps


def classify(run):
    """The failure kinds of a finished run (empty: it passed)."""
    if run.returncode == -1 and run.results is None:
        return ["hang"]
    d = run.results
    if d is None:
        return ["crash"]
    kinds = []
    if "record" in run.args:
        run.bag_gaps = bag_gaps(run.args["record"], d)
        if run.bag_gaps:
            kinds.append("incomplete_bag")
    err = d.get("localization_error_m") or {}
    mean, mx = err.get("mean"), err.get("max")
    held = mean is not None and mean <= HELD_MEAN_M and mx is not None and mx <= HELD_MAX_M
    if held and (d.get("collisions") or 0) > 0:
        kinds.append("collision_while_held")
    if mean is not None and mean > HELD_MEAN_M:
        kinds.append("diverged")
    if d.get("stop_reason") == "no_candidates" and (d.get("coverage") or 0.0) < COVERAGE:
        kinds.append("early_stop")
    return kinds


def summary_lines(figures):
    """The soak summary (also the README's `numbers:soak` section) from its figures."""
    f = figures
    lines = ["==== soak summary (seed %d) ====" % f["seed"],
             "runs: %d in %.0f s wall (%d at a time)" % (f["n"], f["wall_s"], f["jobs"])]
    # Kinds a soak of an older version did not count are left out, not shown as 0.
    lines += ["%-22s %d" % (k + ":", f["counts"][k]) for k in FAILURE_KINDS if k in f["counts"]]
    lines += ["%s %s: %s" % (x["kind"], x["run"], x["reproduce"]) for x in f["failures"]]
    return lines


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--n", type=int, default=200)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--out", default=None)
    p.add_argument("--dry-run", action="store_true", help="draw and list the runs, run nothing")
    a = p.parse_args(argv)
    prov = provenance.collect(provenance.command_line(sys.argv[:1] + (sys.argv[1:] if argv is None else argv)))
    if a.n < 1:
        p.error("--n must be >= 1, got %d" % a.n)
    out = os.path.abspath(a.out or os.path.join(HERE, "..", "runs", "soak-seed%d" % a.seed))
    os.makedirs(out, exist_ok=True)
    drawn = draw_runs(a.n, a.seed, out)
    if a.dry_run:
        for run, world_cmd in drawn:
            print("%s  %s" % (run.name, reproduce(run, world_cmd)))
        return 0
    print("soak: %d runs (seed %d), %d at a time; out %s (runs %s)"
          % (a.n, a.seed, a.jobs, out, ee_runs.sealing()), flush=True)
    start = time.monotonic()
    ee_runs.run_all([r for r, _ in drawn], jobs=a.jobs, log=lambda m: print(m, flush=True))
    wall = time.monotonic() - start
    counts = {k: [] for k in FAILURE_KINDS}
    with open(os.path.join(out, "soak.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "world", "seed", "beacon_mapper", "goal_selector", "planner",
                    "localization_sensors", "faults", "returncode", "stop_reason", "coverage",
                    "error_mean_m", "error_max_m", "collisions", "failures", "reproduce",
                    "bag_gaps"])
        for run, world_cmd in drawn:
            kinds = classify(run)
            for k in kinds:
                counts[k].append((run, world_cmd))
            d = run.results or {}
            err = d.get("localization_error_m") or {}
            w.writerow([run.name, run.label, run.args["seed"], run.args["beacon_mapper"],
                        run.args["goal_selector"], run.args["planner"],
                        run.args["localization_sensors"], "faults" in run.args, run.returncode,
                        d.get("stop_reason"), d.get("coverage"), err.get("mean"), err.get("max"),
                        d.get("collisions"), " ".join(kinds), reproduce(run, world_cmd),
                        "; ".join(getattr(run, "bag_gaps", []))])
    figures = {"n": a.n, "seed": a.seed, "jobs": a.jobs, "wall_s": wall,
               "counts": {k: len(runs) for k, runs in counts.items()},
               "failures": [{"kind": k, "run": run.name,
                             "reproduce": provenance.checkout_relative(reproduce(run, world_cmd), "$PWD/")}
                            for k, runs in counts.items() for run, world_cmd in runs]}
    print()
    for line in summary_lines(figures):
        print(line)
    for run, _ in counts["incomplete_bag"]:
        print("incomplete_bag %s: %s" % (run.name, "; ".join(run.bag_gaps)))
    print("csv: %s" % os.path.join(out, "soak.csv"))
    provenance.write_numbers(os.path.join(out, "numbers.json"), "soak", prov, figures)
    print("numbers: %s" % os.path.join(out, "numbers.json"))
    return 1 if any(counts.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
