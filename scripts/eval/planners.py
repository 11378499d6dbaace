"""E. A* vs RRT on the maps the exploration runs of C built (the report's appendix): planning time,
path length and success rate, by the planner_compare tool (src/tools/planner_compare.cpp:
the planner nodelet's planning grid, random reachable start/goal pairs of observed free cells)."""
import csv
import io
import os
import subprocess

import numpy as np

from . import plotting, stats


def queries(quick):
    return 20 if quick else 100


def compare(run, n_queries, seed, out_dir):
    """planner_compare on run's saved map: list of row dicts; the CSV is kept in the run folder."""
    tool = os.environ.get("EE_PLANNER_COMPARE")  # a planner_compare binary to use instead
    cmd = ([tool] if tool else ["rosrun", "entropy_explorer", "planner_compare"]) + [run.map_yaml, "--queries", str(n_queries),
           "--seed", str(seed)]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=600)
    with open(os.path.join(run.dir, "planner_compare.csv"), "wb") as f:
        f.write(p.stdout)
    if p.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr.decode()))
    rows = list(csv.DictReader(io.StringIO(p.stdout.decode())))
    for r in rows:
        r["map"] = run.name
    return rows


def analyse(runs, report, out_dir, quick):
    report.h(2, "E. A* vs RRT on the built maps (report appendix)")
    maps = [r for n, r in sorted(runs.items()) if r.save_map and n[0] == "c" and r.results is not None
            and os.path.exists(r.map_yaml)]
    n_q = queries(quick)
    rows = []
    for i, r in enumerate(maps):
        rows += compare(r, n_q, i + 1, out_dir)
    report.p("`planner_compare` loads each map saved at the end of the exploration runs of C (%d maps), "
             "builds the planner nodelet's inflated planning grid (robot radius 0.1 m + margin "
             "0.2 m, unknown = free), samples %d start/goal pairs of observed free cells that are "
             "reachable from each other and at least 1 m apart, and plans each with A* and with "
             "RRT (goal bias 0.1, step 0.5 m, 5000 iterations), both smoothed. Times are wall "
             "clock of one core on this shared machine. Length ratio = RRT / A* on the queries "
             "both solved (smoothed, and the planners' raw paths)." % (len(maps), n_q))
    report.csv("e_planner_queries.csv", ["map", "query", "planner", "status", "time_ms", "length_m",
                                         "raw_length_m", "expansions"],
               [[r["map"], int(r["query"]), r["planner"], r["status"], float(r["time_ms"]),
                 float(r["length_m"]), float(r["raw_length_m"]), int(r["expansions"])] for r in rows])
    by = {"astar": [r for r in rows if r["planner"] == "astar"], "rrt": [r for r in rows if r["planner"] == "rrt"]}
    astar_len = {(r["map"], r["query"]): float(r["length_m"]) for r in by["astar"] if r["status"] == "ok"}
    astar_raw = {(r["map"], r["query"]): float(r["raw_length_m"]) for r in by["astar"] if r["status"] == "ok"}
    table, table_csv, times, ratios = [], [], {}, {}
    for planner, rs in by.items():
        ok = [r for r in rs if r["status"] == "ok"]
        t = [float(r["time_ms"]) for r in rs]
        lengths = [float(r["length_m"]) for r in ok]
        ratio = [float(r["length_m"]) / astar_len[(r["map"], r["query"])] for r in ok
                 if astar_len.get((r["map"], r["query"]), 0) > 0]
        raw_ratio = [float(r["raw_length_m"]) / astar_raw[(r["map"], r["query"])] for r in ok
                     if astar_raw.get((r["map"], r["query"]), 0) > 0]
        times[planner], ratios[planner] = t, ratio
        success = len(ok) / len(rs) if rs else None
        p95 = float(np.percentile(t, 95)) if t else None
        table.append([planner, len(rs), stats.fmt(success), stats.fmt(stats.mean(t)), stats.fmt(stats.median(t)),
                      stats.fmt(p95), stats.fmt(stats.mean(lengths)), stats.fmt(stats.mean(ratio)),
                      stats.fmt(stats.mean(raw_ratio))])
        table_csv.append([planner, len(rs), success, stats.mean(t), stats.median(t), p95, stats.mean(lengths),
                          stats.mean(ratio), stats.mean(raw_ratio)])
    header = ["planner", "queries", "success rate", "time mean (ms)", "time median (ms)", "time p95 (ms)",
              "path length mean (m)", "length / A*", "unsmoothed length / A*"]
    report.table("E", header, table)
    report.csv("e_table.csv", ["planner", "queries", "success_rate", "time_mean_ms", "time_median_ms",
                               "time_p95_ms", "length_mean_m", "length_ratio_to_astar",
                               "raw_length_ratio_to_astar"], table_csv)
    fig, axes = plotting.figure(ncols=2, width=4.6, height=3.8)
    ax = axes[0][0]
    ax.boxplot([times["astar"] or [np.nan], times["rrt"] or [np.nan]], labels=["A*", "RRT"])
    ax.set_yscale("log")
    ax.set_ylabel("planning time (ms)")
    ax.set_title("Planning time per query")
    ax = axes[0][1]
    ax.boxplot([ratios["rrt"] or [np.nan]], labels=["RRT"])
    ax.axhline(1.0, color="k", lw=0.6, ls=":")
    ax.set_ylabel("path length / A* path length")
    ax.set_title("Path length relative to A*")
    plotting.save(fig, out_dir, "e_planners.png", report, "A* vs RRT: time and length")
