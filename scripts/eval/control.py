"""D. PD vs open loop on the same fixed routes (the report's Figs. 10-13): both laws drive the
same route file from the same start, seed by seed, so that the control and odometry noise of a
seed is the same for both (the simulator draws the motion noise from its own stream). Cross-track
error of the true position to the route over time, its histogram, per-run mean / median / 95th
percentile and mission time (time to finish the route), and their mean over the seeds with 95 %
confidence intervals, per law and paired by seed."""
import os

import numpy as np
import rospkg
import yaml

from . import bagdata, plotting, stats
from .runner import RunSpec

CONTROLLERS = ("pd", "open_loop")
# Each route is config/routes/<name>.yaml on the world of the same name.
ROUTES = ("default", "round_trip")
MAX_SIM_TIME_S = 300  # a route that is not done by then counts as not finished


def routes(quick):
    return ROUTES[:1] if quick else ROUTES


def seeds(quick):
    return [1, 2] if quick else list(range(1, 11))


def run_name(route, controller, seed):
    return "d_%s_%s_s%d" % (route, controller, seed)


def specs(quick):
    return [RunSpec(run_name(route, ctl, seed),
                    {"world": route, "controller": "waypoints", "route": route, "route_controller": ctl,
                     "localization": "pf", "seed": seed, "max_sim_time": MAX_SIM_TIME_S})
            for route in routes(quick) for ctl in CONTROLLERS for seed in seeds(quick)]


def route_waypoints(route):
    """The route file's waypoints repeated `loops` times (what the route follower drives after
    the robot's start)."""
    path = os.path.join(rospkg.RosPack().get_path("entropy_explorer"), "config", "routes", route + ".yaml")
    with open(path) as f:
        data = yaml.safe_load(f)
    return [tuple(map(float, w)) for w in data["waypoints"]] * int(data.get("loops", 1))


def run_stats(run):
    """What the bag of a run gives: its per-step series, the route it drove, the finite per-step
    cross-track errors (m) and the mission time (s, None when not finished)."""
    d = bagdata.read_run(run.bag_path, positions=True)
    route = bagdata.read_route(run.bag_path)
    return {"data": d, "route": route, "cte": stats.finite(d["cross_track_error_m"]),
            "mission_time_s": bagdata.route_finish_time(route)}


def _plot_over_time(per_run, groups, out_dir, report):
    fig, axes = plotting.figure(ncols=len(groups), width=6.0, height=3.6)
    for ax, (route, by_ctl) in zip(axes[0], groups.items()):
        for ctl, rs in by_ctl.items():
            if rs:
                d = per_run[rs[0].name]["data"]
                ax.plot(d["t"], d["cross_track_error_m"] * 100.0, color=plotting.COLORS[ctl], lw=0.8,
                        label="%s (seed %s)" % (ctl, rs[0].args["seed"]))
        ax.set_title("Cross-track error over time, route %s" % route)
        ax.set_xlabel("sim time (s)")
        ax.set_ylabel("cross-track error (cm)")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    plotting.save(fig, out_dir, "d_cte_over_time.png", report, "cross-track error over time")


def _plot_hist(per_run, groups, out_dir, report):
    fig, axes = plotting.figure(ncols=len(groups), width=6.0, height=3.8)
    for ax, (route, by_ctl) in zip(axes[0], groups.items()):
        pooled = {ctl: np.array([v for r in rs for v in per_run[r.name]["cte"]]) * 100.0
                  for ctl, rs in by_ctl.items()}
        top = max([np.percentile(v, 99.5) for v in pooled.values() if v.size] or [1.0])
        bins = np.linspace(0.0, top, 41)
        for ctl, values in pooled.items():
            if values.size:
                # Shares, not counts: the two laws' missions have different numbers of steps.
                ax.hist(values, bins=bins, weights=np.full(values.size, 1.0 / values.size),
                        color=plotting.COLORS[ctl], alpha=0.5,
                        label="%s: median %.1f, p95 %.1f cm" % (ctl, np.median(values),
                                                                np.percentile(values, 95)))
        ax.set_title("Cross-track error, route %s, all seeds" % route)
        ax.set_xlabel("cross-track error (cm)")
        ax.set_ylabel("share of steps")
        ax.legend(fontsize=8)
    plotting.save(fig, out_dir, "d_cte_hist.png", report, "cross-track error histograms")


def _plot_paths(per_run, groups, out_dir, report):
    fig, axes = plotting.figure(ncols=len(groups), width=5.5, height=4.6)
    for ax, (route, by_ctl) in zip(axes[0], groups.items()):
        first = next((rs[0] for rs in by_ctl.values() if rs), None)
        if first is None:
            continue
        plan = np.array(per_run[first.name]["route"]["plan"])
        if plan.size:
            ax.plot(plan[:, 0], plan[:, 1], color="k", lw=1.2, ls="--", label="route")
        for ctl, rs in by_ctl.items():
            if rs:
                track = per_run[rs[0].name]["data"]["truth"]
                xy = np.array([track[s] for s in sorted(track)])
                if xy.size:
                    ax.plot(xy[:, 0], xy[:, 1], color=plotting.COLORS[ctl], lw=0.9,
                            label="%s, true path (seed %s)" % (ctl, rs[0].args["seed"]))
        ax.set_aspect("equal")
        ax.set_title("Route %s" % route)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.legend(fontsize=7)
    plotting.save(fig, out_dir, "d_paths.png", report, "the route and the true paths of both laws")


# Cross-track statistics over every step of a run, from its results JSON.
CTE_KEYS = (("cross_track_error_m.mean", "CTE mean (m)"), ("cross_track_error_m.median", "CTE median (m)"),
            ("cross_track_error_m.p95", "CTE p95 (m)"))


def _value(run, per_run, key):
    if key == "mission_time_s":
        return per_run[run.name]["mission_time_s"]
    return stats.get_path(run.results, key) if run.results else None


def analyse(runs, report, out_dir):
    report.h(2, "D. PD vs open loop on the same routes (report Figs. 10-13)")
    groups = {route: {ctl: [r for n, r in sorted(runs.items(), key=lambda kv: kv[1].args["seed"])
                            if n.startswith("d_%s_%s_s" % (route, ctl))] for ctl in CONTROLLERS}
              for route in ROUTES}
    groups = {route: g for route, g in groups.items() if any(g.values())}
    n_seeds = max(len(rs) for g in groups.values() for rs in g.values())
    report.p("Both laws drive the same fixed route (`controller:=waypoints`, `route_controller:=pd` "
             "or `open_loop`) from the world's start, %d seed(s) each, SLAM localization: the path is "
             "the robot's first estimated position followed by `config/routes/<route>.yaml`, the same "
             "for both laws on a seed, and a seed gives both the same motion noise. PD steers by the "
             "SLAM estimate; open loop drives each segment's direction at 1 m/s by timing alone. "
             "Cross-track error = distance of the TRUE position to the route at every step; its "
             "mean, median and 95th percentile over a run's steps are the results JSON's "
             "(`cross_track_error_m`). Mission time = the end of the follower's last non-zero "
             "command (bag `cmd_vel_stamped`; '-' = not finished within %d s). Over the seeds: "
             "the mean of the per-run values ± the 95 %% CI of that mean (Student t)."
             % (n_seeds, MAX_SIM_TIME_S))
    per_run = {r.name: run_stats(r) for g in groups.values() for rs in g.values() for r in rs}
    _plot_paths(per_run, groups, out_dir, report)
    _plot_over_time(per_run, groups, out_dir, report)
    _plot_hist(per_run, groups, out_dir, report)

    rows_csv = []
    for n, st in sorted(per_run.items()):
        d = st["data"]
        for step, t, e in zip(d["step"], d["t"], d["cross_track_error_m"]):
            rows_csv.append((n, int(step), float(t), float(e)))
    report.csv("d_cross_track.csv", ["run", "step", "t_s", "cross_track_error_m"], rows_csv)

    summary, summary_csv = [], []
    for route, by_ctl in groups.items():
        for ctl, rs in by_ctl.items():
            finished = sum(per_run[r.name]["mission_time_s"] is not None for r in rs)
            times = [per_run[r.name]["mission_time_s"] for r in rs]
            summary.append([route, ctl, len(rs), finished] +
                           [report.agg_cell("D-mean", rs, k) for k, _ in CTE_KEYS] +
                           [stats.fmt_ci(stats.mean(times), stats.ci95(times)),
                            report.agg_cell("D-mean", rs, "collisions")])
            csv_row = [route, ctl, len(rs), finished]
            for key in [k for k, _ in CTE_KEYS] + ["mission_time_s", "collisions"]:
                values = [_value(r, per_run, key) for r in rs]
                csv_row += [stats.mean(values), stats.ci95(values)]
            summary_csv.append(csv_row)
    report.p("**Mean over the seeds ± 95 % CI**:")
    report.table("D-mean", ["route", "controller", "seeds", "finished"] + [h for _, h in CTE_KEYS] +
                 ["mission time (s)", "collisions"], summary)
    summary_keys = [k for k, _ in CTE_KEYS] + ["mission_time_s", "collisions"]
    report.csv("d_summary.csv", ["route", "controller", "seeds", "finished"] +
               ["%s_%s" % (k, q) for k in summary_keys for q in ("mean", "ci95")], summary_csv)

    paired, paired_csv = [], []
    paired_keys = [k for k, _ in CTE_KEYS] + ["mission_time_s"]
    for route, by_ctl in groups.items():
        by_seed = {ctl: {r.args["seed"]: r for r in rs} for ctl, rs in by_ctl.items()}
        common = sorted(set(by_seed["pd"]) & set(by_seed["open_loop"]))
        row, csv_row = [route, len(common)], [route, len(common)]
        for key in paired_keys:
            pairs = [(_value(by_seed["open_loop"][s], per_run, key), _value(by_seed["pd"][s], per_run, key))
                     for s in common]
            diffs = [a - b for a, b in pairs if a is not None and b is not None]
            row.append(stats.fmt_ci(stats.mean(diffs), stats.ci95(diffs)))
            csv_row += [stats.mean(diffs), stats.ci95(diffs)]
        paired.append(row)
        paired_csv.append(csv_row)
    report.p("**Open loop − PD, paired by seed** (mean of the per-seed differences ± 95 % CI; "
             "a CI that excludes 0 is a difference beyond the seed-to-seed spread):")
    report.table("D-paired", ["route", "seeds"] + [h for _, h in CTE_KEYS] + ["mission time (s)"], paired)
    report.csv("d_paired.csv", ["route", "seeds"] + ["%s_diff_%s" % (k, q) for k in paired_keys
                                                     for q in ("mean", "ci95")], paired_csv)

    json_keys = list(CTE_KEYS) + [("cross_track_error_m.samples", "samples"), ("sim_time_s", "sim time (s)"),
                                  ("localization_error_m.mean", "loc. error (m)"), ("collisions", "collisions")]
    rows, table_csv = [], []
    for route, by_ctl in groups.items():
        for ctl, rs in by_ctl.items():
            for r in rs:
                st = per_run[r.name]
                rows.append([r.name, route, ctl, r.args["seed"]] +
                            [report.json_cell("D", r, k) for k, _ in json_keys] +
                            [stats.fmt(st["mission_time_s"]), stats.fmt(stats.mean(st["cte"]))])
                table_csv.append([r.name, route, ctl, r.args["seed"]] +
                                 [stats.get_path(r.results, k) if r.results else None for k, _ in json_keys] +
                                 [st["mission_time_s"]])
    report.p("Per run (results JSON; mission time and the bag's CTE mean from the bag):")
    report.table("D", ["run", "route", "controller", "seed"] + [h for _, h in json_keys] +
                 ["mission time (s)", "bag: CTE mean (m)"], rows)
    report.csv("d_table.csv", ["run", "route", "controller", "seed"] + [k for k, _ in json_keys] +
               ["mission_time_s"], table_csv)
