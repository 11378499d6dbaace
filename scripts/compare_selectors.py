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
import provenance  # noqa: E402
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


def fmt_ms(ms, digits):
    """"mean ± std" of a {"mean", "std"} figure, "-" for None."""
    if ms is None:
        return "-"
    return "%.*f ± %.*f" % (digits, ms["mean"], digits, ms["std"])


def paired_ratio(rows, base_rows, key):
    """mean(key of rows) / mean(key of base_rows) over the seeds where both reached it."""
    base = {r["seed"]: r[key] for r in base_rows if r[key] is not None}
    pairs = [(r[key], base[r["seed"]]) for r in rows if r[key] is not None and r["seed"] in base]
    if not pairs:
        return None, 0
    a = sum(p[0] for p in pairs)
    b = sum(p[1] for p in pairs)
    return (a / b if b > 0 else None), len(pairs)


def group_figures(group, base_group, is_baseline):
    """The figures of one (world, selector) row of the table."""
    times = [r["_time"] for r in group if r["_time"] is not None]
    paths = [r["_path"] for r in group if r["_path"] is not None]
    collisions = [r["collisions"] for r in group if r["collisions"] is not None]
    g = {"runs": len(group), "reached": len(times),
         "stop_reasons": dict(collections.Counter(r["stop_reason"] for r in group)),
         "collisions": sum(collisions), "runs_with_collisions": sum(1 for c in collisions if c > 0)}
    for name, values in (("time_s", times), ("path_m", paths)):
        m, sd = mean_std(values)
        g[name] = None if m is None else {"mean": m, "std": sd}
    if not is_baseline and base_group:
        for name, key in (("time_ratio", "_time"), ("path_ratio", "_path")):
            ratio, n = paired_ratio(group, base_group, key)
            g[name] = {"ratio": ratio, "n": n}
    return g


def table_figures(rows, worlds, selectors, threshold, baseline="frontier"):
    """Per world and selector, and the geometric means of the ratios over the worlds."""
    by = collections.defaultdict(list)
    for r in rows:
        by[(r["world"], r["selector"])].append(r)
    groups = []
    log_ratios = collections.defaultdict(lambda: {"time_ratio": [], "path_ratio": []})
    for w in worlds:
        for s in selectors:
            if not by[(w, s)]:
                continue
            g = dict(world=w, selector=s, **group_figures(by[(w, s)], by[(w, baseline)], s == baseline))
            groups.append(g)
            for key in ("time_ratio", "path_ratio"):
                if g.get(key) and g[key]["ratio"] is not None:
                    log_ratios[s][key].append(math.log(g[key]["ratio"]))
    means = []
    for s in selectors:
        logs = log_ratios[s]
        if s == baseline or not logs["time_ratio"]:
            continue
        means.append({"selector": s, "baseline": baseline, "worlds": len(logs["time_ratio"]),
                      "time": math.exp(sum(logs["time_ratio"]) / len(logs["time_ratio"])),
                      "path": math.exp(sum(logs["path_ratio"]) / len(logs["path_ratio"]))})
    return {"threshold": threshold, "baseline": baseline, "groups": groups, "geometric_means": means}


def table(figures):
    """The markdown table and the geometric-mean lines of table_figures."""
    pct = "%g %%" % (figures["threshold"] * 100)
    baseline = figures["baseline"]
    lines = ["| world | selector | runs | reached %s | time to %s (s) | path to %s (m) | "
             "time / %s | path / %s | stop reasons | collisions |" % (pct, pct, pct, baseline, baseline),
             "|---|---|---|---|---|---|---|---|---|---|"]
    for g in figures["groups"]:
        ratio_cells = []
        for key in ("time_ratio", "path_ratio"):
            r = g.get(key)
            ratio_cells.append("" if r is None else "-" if r["ratio"] is None
                               else "%.2f (n=%d)" % (r["ratio"], r["n"]))
        reason_text = ", ".join("%s %d" % (k, v) for k, v in sorted(g["stop_reasons"].items()))
        lines.append("| %s | %s | %d | %d | %s | %s | %s | %s | %s | %d (%d runs) |" % (
            g["world"], g["selector"], g["runs"], g["reached"], fmt_ms(g["time_s"], 1),
            fmt_ms(g["path_m"], 1), ratio_cells[0], ratio_cells[1], reason_text, g["collisions"],
            g["runs_with_collisions"]))
    summary = ["%s / %s over %d worlds (geometric mean of the per-world ratios): time %.2f, path %.2f"
               % (m["selector"], m["baseline"], m["worlds"], m["time"], m["path"])
               for m in figures["geometric_means"]]
    return lines, summary


def render(figures):
    """table.md's text (also the README's `numbers:compare` section) from the sweep's figures."""
    lines, summary = table(figures)
    notes = ["", "Seeds %s, max_sim_time %g s per run, %d runs in %.0f s wall (%d at a time)." % (
        figures["seeds"], figures["max_sim_time_s"], figures["runs"], figures["wall_s"], figures["jobs"]),
        "Mean ± std over the runs that reached the threshold; a run that never reached it is "
        "counted in `runs` but not in `reached`. Ratios: mean of the selector over mean of "
        "frontier on the seeds where both reached it (n)."]
    if figures["missing_runs"]:
        notes.append("Runs without results JSON: " + ", ".join(figures["missing_runs"]))
    return "\n".join(lines + notes + [""] + summary) + "\n"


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
    prov = provenance.collect(provenance.command_line(sys.argv))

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
    figures = table_figures(rows, [w[0] for w in worlds], selectors, a.threshold)
    missing = [r for r in rows if r["stop_reason"] == "no_results"]
    figures.update({"seeds": a.seeds, "worlds": [w[0] for w in worlds], "selectors": selectors,
                    "max_sim_time_s": a.max_sim_time, "extra": a.extra, "runs": len(rows),
                    "wall_s": wall, "jobs": a.jobs,
                    "missing_runs": ["%s/%s/s%d" % (r["world"], r["selector"], r["seed"]) for r in missing]})
    text = render(figures)
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(text)
    provenance.write_numbers(os.path.join(out, "numbers.json"), "compare", prov, figures)
    print()
    print(text)
    print("csv:   %s\ntable: %s\nnumbers: %s" % (os.path.join(out, "runs.csv"), os.path.join(out, "table.md"),
                                                os.path.join(out, "numbers.json")))
    return 0 if not missing else 1


if __name__ == "__main__":
    sys.exit(main())
