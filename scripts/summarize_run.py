#!/usr/bin/env python3
"""Print a short summary of a recorded run: steps, sim time, collisions, path length, the error of
the odometry (and of the SLAM estimate when `pose` was recorded), and with --results the stop
reason, coverage and beacons of its results JSON. With --numbers it also writes those figures
as a numbers.json (scripts/provenance.py), with the provenance block of --provenance (a file
`provenance.py --command ...` wrote when the run started) or, without it, of now.

usage: summarize_run.py BAG [--results results.json] [--numbers numbers.json]
                            [--provenance provenance.json]"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import provenance  # noqa: E402


def bag_figures(path):
    """The figures of a run's bag (raises ValueError when it has no ground_truth)."""
    import rosbag  # here, so that summary_lines can be used without ROS
    truth, odom, pose = {}, {}, {}
    status = None
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages():
            name = topic.lstrip("/")
            if name == "ground_truth":
                truth[msg.header.stamp.to_nsec()] = (msg.pose.pose.position.x, msg.pose.pose.position.y)
            elif name == "odom":
                odom[msg.header.stamp.to_nsec()] = (msg.pose.pose.position.x, msg.pose.pose.position.y)
            elif name == "pose":
                pose[msg.header.stamp.to_nsec()] = (msg.pose.pose.position.x, msg.pose.pose.position.y)
            elif name == "simulator/status":
                status = msg
    if not truth:
        raise ValueError("%s: no ground_truth messages" % path)
    stamps = sorted(truth)
    f = {"steps_recorded": len(stamps), "sim_first_s": stamps[0] * 1e-9, "sim_last_s": stamps[-1] * 1e-9}
    if status is not None:
        f.update({"collisions": status.collisions, "path_length_m": status.path_length_m,
                  "rejected_commands": status.rejected_commands,
                  "watchdog_resends": status.watchdog_resends,
                  "watchdog_advances": status.watchdog_advances})
    for key, est in (("odometry_error_m", odom), ("slam_error_m", pose)):
        common = [s for s in stamps if s in est]
        if common:
            errors = [math.dist(truth[s], est[s]) for s in common]
            f[key] = {"final": errors[-1], "mean": sum(errors) / len(errors), "max": max(errors)}
    return f


def results_figures(results):
    """The figures of a results JSON (dict) the summary shows."""
    f = {"world": results.get("world"), "seed": results.get("seed"),
         "stop_reason": results.get("stop_reason"), "sim_time_s": results.get("sim_time_s"),
         "real_time_factor": results.get("real_time_factor"), "coverage": results.get("coverage"),
         "time_to_coverage_s": results.get("time_to_coverage_s")}
    if isinstance(results.get("beacons"), dict):
        f["beacons"] = {k: results["beacons"].get(k) for k in ("true", "mapped", "spurious")}
    return f


def summary_lines(f):
    """The summary's lines for figures `f` (bag_figures, results_figures and "bag" merged); the
    same lines go into the README's `numbers:run` section."""
    lines = []
    if "bag" in f:
        lines.append("bag:              %s" % f["bag"])
    lines.append("steps recorded:   %d (sim %.1f s .. %.1f s)" % (f["steps_recorded"], f["sim_first_s"],
                                                                  f["sim_last_s"]))
    if "collisions" in f:
        lines.append("collisions:       %d" % f["collisions"])
        lines.append("path length:      %.2f m" % f["path_length_m"])
        lines.append("rejected cmd_vel: %d, watchdog re-sends: %d, advances without command: %d"
                     % (f["rejected_commands"], f["watchdog_resends"], f["watchdog_advances"]))
    for key, label in (("odometry_error_m", "odometry"), ("slam_error_m", "SLAM")):
        if key in f:
            e = f[key]
            lines.append("%-17s final %.3f m, mean %.3f m, max %.3f m" % (label + " error:", e["final"],
                                                                         e["mean"], e["max"]))
    if f.get("stop_reason") is not None:
        lines.append("stop reason:      %s after %.1f s sim (%.1fx real time)"
                     % (f["stop_reason"], f["sim_time_s"], f["real_time_factor"]))
    if f.get("coverage") is not None:
        t95 = (f.get("time_to_coverage_s") or {}).get("0.95")
        lines.append("coverage:         %.3f (%s)" % (f["coverage"], "95% not reached" if t95 is None
                                                         else "95%% at %g s" % t95))
    b = f.get("beacons")
    if b and b.get("true") is not None:
        lines.append("beacons:          %s of %s mapped, %s spurious" % (b["mapped"], b["true"], b["spurious"]))
    return lines


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("bag")
    p.add_argument("--results", help="the run's results JSON (stop reason, coverage, beacons)")
    p.add_argument("--numbers", help="write the figures here as numbers.json (kind run)")
    p.add_argument("--provenance", help="provenance block written when the run started")
    return p.parse_args(argv)


def main(argv):
    a = parse_args(argv)
    try:
        f = bag_figures(a.bag)
    except ValueError as e:
        print(e)
        return 1
    f["bag"] = a.bag
    if a.results:
        try:
            with open(a.results) as fh:
                f.update(results_figures(json.load(fh)))
        except (OSError, ValueError) as e:
            print("%s: unreadable results JSON: %s" % (a.results, e))
    for line in summary_lines(f):
        print(line)
    if a.numbers:
        if a.provenance:
            with open(a.provenance) as fh:
                prov = json.load(fh)
        else:
            prov = provenance.collect(provenance.command_line(sys.argv))
        f["bag"] = provenance.checkout_relative(os.path.realpath(a.bag))
        provenance.write_numbers(a.numbers, "run", prov, f)
        print("numbers:          %s" % a.numbers)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
