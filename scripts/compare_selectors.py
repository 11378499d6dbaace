#!/usr/bin/env python3
"""Exploration quality of the goal selectors: time and path length to 95 % coverage,
every world x seed x selector one headless lockstep `explore.launch` run.

usage: compare_selectors.py [--worlds default,maze,generated:1,generated:2,generated:3]
                            [--seeds 1-10] [--selectors entropy,frontier] [--jobs 2]
                            [--max-sim-time 600] [--out DIR] [--reuse] [--threshold 0.95]

A world is a name in config/worlds/, a path to a world YAML, or `generated:N`: the world
`generate_world --seed N` writes (deterministic), put in DIR/worlds/generated_N.yaml.
Writes DIR/runs.csv (one row per run, runs that never reached the threshold included, with an
empty time) and DIR/table.md (per world and selector: runs, runs that reached the threshold,
mean +- std of the time and path length to it over the runs that reached it, the ratio to
`frontier` over the seeds both reached, stop reasons, collisions), and prints the table.
--reuse keeps the results of runs already in DIR (to resume an interrupted comparison).
Needs the workspace sourced (source <ws>/devel/setup.bash); `make compare` does that.
"""
import argparse
import collections
import csv
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ee_runs  # noqa: E402
from eval import stats  # noqa: E402

CSV_COLUMNS = ["world", "selector", "seed", "returncode", "wall_s", "stop_reason", "sim_time_s",
               "coverage", "time_to_0.9_s", "time_to_0.95_s", "time_to_0.99_s",
               "path_to_0.9_m", "path_to_0.95_m", "path_to_0.99_m", "path_length_m",
               "collisions", "real_time_factor", "results"]


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        if "-" in part:
            lo, hi = part.split("-")
            seeds.extend(range(int(lo), int(hi) + 1))
        elif part:
            seeds.append(int(part))
    return seeds


def resolve_world(spec, out_dir):
    """(label, launch argument value) of a world spec."""
    if spec.startswith("generated:"):
        seed = int(spec.split(":", 1)[1])
        path = ee_runs.generate_world(seed, os.path.join(out_dir, "worlds", "generated_%d.yaml" % seed))
        return "generated_%d" % seed, path
    if "/" in spec or spec.endswith(".yaml"):
        path = os.path.abspath(spec)
        return os.path.splitext(os.path.basename(path))[0], path
    return spec, spec


def row_of(world, selector, seed, run, threshold):
    d = run.results or {}
    key = "%g" % threshold
    times = d.get("time_to_coverage_s") or {}
    lengths = d.get("path_length_to_coverage_m") or {}
    row = {"world": world, "selector": selector, "seed": seed, "returncode": run.returncode,
           "wall_s": None if run.wall_s is None else round(run.wall_s, 2),
           "stop_reason": d.get("stop_reason") if run.results else "no_results",
           "sim_time_s": d.get("sim_time_s"), "coverage": d.get("coverage"),
           "path_length_m": d.get("path_length_m"), "collisions": d.get("collisions"),
           "real_time_factor": d.get("real_time_factor"), "results": run.results_path}
    for t in ("0.9", "0.95", "0.99"):
        row["time_to_%s_s" % t] = times.get(t)
        row["path_to_%s_m" % t] = lengths.get(t)
    row["_time"] = times.get(key)
    row["_path"] = lengths.get(key)
    return row


def mean_std(values):
    """Mean and sample std (eval.stats) of `values`; (None, None) for none."""
    if not values:
        return None, None
    return stats.mean(values), stats.std(values)


def fmt_ms(values, digits):
    m, s = mean_std(values)
    if m is None:
        return "-"
    return "%.*f ± %.*f" % (digits, m, digits, s)


def paired_ratio(rows, base_rows, key):
    """mean(key of rows) / mean(key of base_rows) over the seeds where both reached it."""
    base = {r["seed"]: r[key] for r in base_rows if r[key] is not None}
    pairs = [(r[key], base[r["seed"]]) for r in rows if r[key] is not None and r["seed"] in base]
    if not pairs:
        return None, 0
    a = sum(p[0] for p in pairs)
    b = sum(p[1] for p in pairs)
    return (a / b if b > 0 else None), len(pairs)


def table(rows, worlds, selectors, threshold, baseline="frontier"):
    pct = "%g %%" % (threshold * 100)
    lines = ["| world | selector | runs | reached %s | time to %s (s) | path to %s (m) | "
             "time / %s | path / %s | stop reasons | collisions |" % (pct, pct, pct, baseline, baseline),
             "|---|---|---|---|---|---|---|---|---|---|"]
    by = collections.defaultdict(list)
    for r in rows:
        by[(r["world"], r["selector"])].append(r)
    log_ratios = collections.defaultdict(lambda: {"_time": [], "_path": []})
    for w in worlds:
        for s in selectors:
            group = by[(w, s)]
            if not group:
                continue
            times = [r["_time"] for r in group if r["_time"] is not None]
            paths = [r["_path"] for r in group if r["_path"] is not None]
            ratio_cells = []
            for key in ("_time", "_path"):
                if s == baseline or not by[(w, baseline)]:
                    ratio_cells.append("")
                    continue
                ratio, n = paired_ratio(group, by[(w, baseline)], key)
                if ratio is None:
                    ratio_cells.append("-")
                else:
                    ratio_cells.append("%.2f (n=%d)" % (ratio, n))
                    log_ratios[s][key].append(math.log(ratio))
            reasons = collections.Counter(r["stop_reason"] for r in group)
            reason_text = ", ".join("%s %d" % (k, v) for k, v in sorted(reasons.items()))
            collisions = [r["collisions"] for r in group if r["collisions"] is not None]
            hit = sum(1 for c in collisions if c > 0)
            lines.append("| %s | %s | %d | %d | %s | %s | %s | %s | %s | %d (%d runs) |" % (
                w, s, len(group), len(times), fmt_ms(times, 1), fmt_ms(paths, 1), ratio_cells[0],
                ratio_cells[1], reason_text, sum(collisions), hit))
    summary = []
    for s in selectors:
        if s == baseline or not log_ratios[s]["_time"]:
            continue
        gt = math.exp(sum(log_ratios[s]["_time"]) / len(log_ratios[s]["_time"]))
        gp = math.exp(sum(log_ratios[s]["_path"]) / len(log_ratios[s]["_path"]))
        summary.append("%s / %s over %d worlds (geometric mean of the per-world ratios): time %.2f, "
                       "path %.2f" % (s, baseline, len(log_ratios[s]["_time"]), gt, gp))
    return lines, summary


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--worlds", default="default,maze,generated:1,generated:2,generated:3")
    p.add_argument("--seeds", default="1-10")
    p.add_argument("--selectors", default="entropy,frontier")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--max-sim-time", type=float, default=600.0,
                   help="sim seconds per run (the launch's max_sim_time)")
    p.add_argument("--timeout-s", type=float, default=600.0, help="wall seconds per run")
    p.add_argument("--threshold", type=float, default=0.95, choices=[0.9, 0.95, 0.99])
    p.add_argument("--out", default=None)
    p.add_argument("--reuse", action="store_true")
    p.add_argument("--extra", default="", help="more launch arguments, e.g. 'planner:=rrt'")
    a = p.parse_args()

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = os.path.abspath(a.out or os.path.join(root, "runs", time.strftime("%Y%m%d-%H%M%S") + "-compare"))
    os.makedirs(out, exist_ok=True)
    seeds = parse_seeds(a.seeds)
    selectors = [s for s in a.selectors.split(",") if s]
    worlds = [resolve_world(w, out) for w in a.worlds.split(",") if w]
    extra = dict(kv.split(":=", 1) for kv in a.extra.split())

    jobs = []
    for label, world in worlds:
        for seed in seeds:
            for sel in selectors:
                name = "%s-%s-s%d" % (label, sel, seed)
                args = dict(extra, world=world, seed=seed, goal_selector=sel,
                            max_sim_time="%g" % a.max_sim_time)
                jobs.append(((label, sel, seed),
                             ee_runs.Run(name, args, os.path.join(out, name), timeout_s=a.timeout_s)))
    print("%d runs (%d worlds x %d seeds x %d selectors), %d at a time, max_sim_time %g s; out %s"
          % (len(jobs), len(worlds), len(seeds), len(selectors), a.jobs, a.max_sim_time, out))
    start = time.monotonic()
    ee_runs.run_all([j[1] for j in jobs], jobs=a.jobs, reuse=a.reuse)
    wall = time.monotonic() - start

    rows = [row_of(w, s, seed, run, a.threshold) for (w, s, seed), run in jobs]
    with open(os.path.join(out, "runs.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=CSV_COLUMNS, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    lines, summary = table(rows, [w[0] for w in worlds], selectors, a.threshold)
    missing = [r for r in rows if r["stop_reason"] == "no_results"]
    notes = ["", "Seeds %s, max_sim_time %g s per run, %d runs in %.0f s wall (%d at a time)." % (
        a.seeds, a.max_sim_time, len(rows), wall, a.jobs),
        "Mean ± std over the runs that reached the threshold; a run that never reached it is "
        "counted in `runs` but not in `reached`. Ratios: mean of the selector over mean of "
        "frontier on the seeds where both reached it (n)."]
    if missing:
        notes.append("Runs without results JSON: " + ", ".join(
            "%s/%s/s%d" % (r["world"], r["selector"], r["seed"]) for r in missing))
    text = "\n".join(lines + notes + [""] + summary) + "\n"
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(text)
    print()
    print(text)
    print("csv:   %s\ntable: %s" % (os.path.join(out, "runs.csv"), os.path.join(out, "table.md")))
    return 0 if not missing else 1


if __name__ == "__main__":
    sys.exit(main())
