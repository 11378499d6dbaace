"""C. Exploration: normalised entropy and coverage over time, entropy vs frontier selector (vs a
teleop bag when given), time to 90 / 95 / 99 % coverage (the report's Figs. 8-9)."""
import os

from . import bagdata, plotting, stats
from .runner import RunSpec

SELECTORS = ("entropy", "frontier")
LEVELS = ("0.9", "0.95", "0.99")


def seeds(quick):
    return [1] if quick else [1, 2, 3]


def max_sim_time(quick):
    return 150 if quick else 600


def specs(quick):
    return [RunSpec("c_%s_s%d" % (sel, seed),
                    {"world": "default", "goal_selector": sel, "controller": "pd", "seed": seed,
                     "max_sim_time": max_sim_time(quick)}, save_map=True)
            for sel in SELECTORS for seed in seeds(quick)]


def analyse(runs, report, out_dir, teleop_bag=None):
    report.h(2, "C. Exploration: entropy vs frontier selector (report Figs. 8-9)")
    by_sel = {s: [r for n, r in sorted(runs.items()) if n.startswith("c_%s_s" % s)] for s in SELECTORS}
    limit = next(iter(runs.values())).args["max_sim_time"] if runs else None
    report.p("Autonomous exploration of the `default` world with the entropy-gradient selector "
             "(the report's) and the nearest-frontier baseline, PD control, A*, SLAM; %d seed(s) "
             "each, at most %s s sim. Normalised entropy = mean H / ln 2 of the map, coverage = "
             "share of the true reachable free cells observed, per step from the bag's `metrics` "
             "topic; times to coverage from the results JSON (first step at the level, '-' = not "
             "reached)." % (max(len(v) for v in by_sel.values()), limit))
    series = {n: bagdata.read_run(r.bag_path) for n, r in runs.items()}
    teleop = None
    if teleop_bag:
        d = bagdata.read_run(teleop_bag)
        if len(d["step"]):
            teleop = (d["t"] - d["t"][0], d["normalized_entropy"], d["coverage"])
        else:
            t, h = bagdata.entropy_from_maps(teleop_bag)
            teleop = (t, h, None)
        report.p("Teleop bag: `%s` (%s)." % (teleop_bag, "metrics topic" if len(d["step"])
                                                 else "entropy from its `map` messages; no coverage"))

    for field, name, label in (("normalized_entropy", "c_entropy.png", "normalised map entropy"),
                               ("coverage", "c_coverage.png", "coverage of the reachable free area")):
        fig, ax = plotting.figure(width=7.0, height=4.2)
        ax = ax[0][0]
        for sel, rs in by_sel.items():
            for i, r in enumerate(rs):
                d = series[r.name]
                ax.plot(d["t"], d[field], color=plotting.COLORS[sel], alpha=1.0 if i == 0 else 0.45,
                        lw=1.4 if i == 0 else 0.9, label=sel if i == 0 else None)
        if teleop is not None and (field == "normalized_entropy" or teleop[2] is not None):
            ax.plot(teleop[0], teleop[1] if field == "normalized_entropy" else teleop[2],
                    color=plotting.COLORS["teleop"], label="teleop")
        if field == "coverage":
            for level in LEVELS:
                ax.axhline(float(level), color="k", lw=0.5, ls=":")
        ax.set_xlabel("sim time (s)")
        ax.set_ylabel(label)
        ax.set_title(label[0].upper() + label[1:] + " over time, default world")
        ax.legend()
        ax.grid(alpha=0.3)
        plotting.save(fig, out_dir, name, report, label + " over time")

    rows_csv = []
    for n, d in sorted(series.items()):
        for s, t, h, c in zip(d["step"], d["t"], d["normalized_entropy"], d["coverage"]):
            rows_csv.append((n, int(s), float(t), float(h), float(c)))
    report.csv("c_entropy_coverage.csv", ["run", "step", "t_s", "normalized_entropy", "coverage"], rows_csv)

    keys = [("coverage", "coverage"), ("time_to_coverage_s.[0.9]", "90 % at (s)"),
            ("time_to_coverage_s.[0.95]", "95 % at (s)"), ("time_to_coverage_s.[0.99]", "99 % at (s)"),
            ("normalized_entropy.final", "final entropy"), ("path_length_m", "path (m)"),
            ("sim_time_s", "sim time (s)"), ("stop_reason", "stop"), ("collisions", "collisions")]
    rows = []
    for sel, rs in by_sel.items():
        for r in rs:
            rows.append([r.name, sel] + [report.json_cell("C", r, k) for k, _ in keys])
    report.table("C", ["run", "selector"] + [h for _, h in keys], rows)
    agg_keys = keys[:7]
    rows = [[sel, len(rs)] + [report.agg_cell("C-mean", rs, k) for k, _ in agg_keys]
            for sel, rs in by_sel.items()]
    report.p("Mean over the seeds ± 95 % CI (runs that did not reach a level are left out of its mean):")
    report.table("C-mean", ["selector", "seeds"] + [h for _, h in agg_keys], rows)
    report.csv("c_table.csv", ["run", "selector"] + [k for k, _ in keys],
               [[r.name, sel] + [stats.get_path(r.results, k) if r.results else None for k, _ in keys]
                for sel, rs in by_sel.items() for r in rs])
    return os.path.exists(teleop_bag) if teleop_bag else None
