"""C. Exploration: normalised entropy and coverage over time, entropy vs frontier selector (vs a
teleop bag when given, e.g. scripts/make_teleop_bag.py's scripted keyboard teleop), time to
90 / 95 / 99 % coverage (the report's Figs. 8-9)."""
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
    teleop = read_teleop(teleop_bag) if teleop_bag else None
    if teleop is not None:
        report.p("Teleop bag: `%s`, driven by %s (%s)." % (teleop_bag, teleop["driver"], teleop["source"]))

    for field, name, label in (("normalized_entropy", "c_entropy.png", "normalised map entropy"),
                               ("coverage", "c_coverage.png", "coverage of the reachable free area")):
        fig, ax = plotting.figure(width=7.0, height=4.2)
        ax = ax[0][0]
        for sel, rs in by_sel.items():
            for i, r in enumerate(rs):
                d = series[r.name]
                ax.plot(d["t"], d[field], color=plotting.COLORS[sel], alpha=1.0 if i == 0 else 0.45,
                        lw=1.4 if i == 0 else 0.9, label=sel if i == 0 else None)
        if teleop is not None and teleop[field] is not None:
            ax.plot(teleop["t"], teleop[field], color=plotting.COLORS["teleop"], label=teleop["label"])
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
    if teleop is not None:
        teleop_table(by_sel, series, teleop, report)
    return os.path.exists(teleop_bag) if teleop_bag else None


def read_teleop(path):
    """A teleop run's curves from its bag: per step from its `metrics` topic, or (a bag of
    another recorder) the entropy of its `map` messages, without coverage. The label is the
    driver the bag names (scripts/make_teleop_bag.py: "scripted keyboard teleop"), else
    "keyboard teleop"."""
    problem = bagdata.check_series_bag(path)
    if problem:
        raise ValueError("teleop bag: " + problem)
    driver = bagdata.driver(path)
    out = {"driver": driver or "an unnamed driver (the bag has no %s)" % bagdata.DRIVER_TOPIC,
           "label": driver.split(":", 1)[0] if driver else "keyboard teleop"}
    d = bagdata.read_run(path)
    if len(d["step"]):
        out.update(t=d["t"], normalized_entropy=d["normalized_entropy"], coverage=d["coverage"],
                   source="per step from its metrics topic")
    else:
        t, h = bagdata.entropy_from_maps(path)
        out.update(t=t, normalized_entropy=h, coverage=None,
                   source="entropy from its map messages; no coverage")
    return out


def teleop_table(by_sel, series, teleop, report):
    """Teleop vs autonomous: final normalised entropy and time to 90 % coverage, the autonomous
    runs' from their results JSON, the teleop's from its bag; and each at the teleop's last time."""
    t_end = float(teleop["t"][-1])
    final = float(teleop["normalized_entropy"][-1])
    t90 = None if teleop["coverage"] is None else bagdata.time_to_level(teleop["t"], teleop["coverage"], 0.9)
    at_end = "bag: entropy at %s s" % stats.fmt(t_end)
    report.p("%s vs the autonomous runs above: normalised entropy at the end of each run and time to "
             "90 %% coverage (autonomous: mean over the seeds ± 95 %% CI of the results JSON; %s: its "
             "bag's `metrics`), and the entropy of every run at the teleop's last time (bags)."
             % (teleop["label"][0].upper() + teleop["label"][1:], teleop["label"]))
    rows = [[teleop["label"], "1 (bag)", stats.fmt(final), stats.fmt(t90), stats.fmt(t_end), stats.fmt(final)]]
    csv_rows = [[teleop["label"], 1, final, t90, t_end, final]]
    for sel, rs in by_sel.items():
        values = [bagdata.value_at(series[r.name]["t"], series[r.name]["normalized_entropy"], t_end) for r in rs]
        rows.append(["%s (autonomous)" % sel, len(rs), report.agg_cell("C-teleop", rs, "normalized_entropy.final"),
                     report.agg_cell("C-teleop", rs, "time_to_coverage_s.[0.9]"),
                     report.agg_cell("C-teleop", rs, "sim_time_s"), stats.fmt(stats.mean(values))])
        csv_rows.append([sel, len(rs)] + [stats.mean([stats.get_path(r.results, k) if r.results else None
                                                      for r in rs])
                                          for k in ("normalized_entropy.final", "time_to_coverage_s.[0.9]",
                                                    "sim_time_s")] + [stats.mean(values)])
    report.table("C-teleop", ["driver", "runs", "final entropy", "90 % at (s)", "sim time (s)", at_end], rows)
    report.csv("c_teleop.csv", ["driver", "runs", "final_normalized_entropy", "time_to_coverage_0.9_s",
                                "sim_time_s", "normalized_entropy_at_teleop_end"], csv_rows)
