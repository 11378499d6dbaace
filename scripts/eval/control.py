"""D. PD vs open loop: cross-track error of the true position to the plan over time and its
histogram, mean and median, mission duration (the report's Figs. 10-13)."""
import numpy as np

from . import bagdata, plotting, stats
from .exploration import max_sim_time, seeds
from .runner import RunSpec


def specs(quick):
    # The PD runs are exploration's entropy runs (same launch arguments); only open loop is new.
    return [RunSpec("d_open_loop_s%d" % seed,
                    {"world": "default", "goal_selector": "entropy", "controller": "open_loop",
                     "seed": seed, "max_sim_time": max_sim_time(quick)}, save_map=True)
            for seed in seeds(quick)]


def analyse(runs, report, out_dir):
    report.h(2, "D. PD vs open-loop control (report Figs. 10-13)")
    by_ctl = {"pd": [r for n, r in sorted(runs.items()) if n.startswith("c_entropy_s")],
              "open_loop": [r for n, r in sorted(runs.items()) if n.startswith("d_open_loop_s")]}
    report.p("Entropy exploration of `default` with the PD controller (the runs of C) and with the "
             "open-loop controller (segment directions at nominal speed by timing alone). "
             "Cross-track error = distance of the TRUE position to the current plan, every step "
             "with a plan (bag `metrics`); mean, median and mission duration from the results JSON.")
    series = {r.name: bagdata.read_run(r.bag_path) for rs in by_ctl.values() for r in rs}
    fig, axes = plotting.figure(nrows=2, width=7.5, height=3.0)
    for ax, (ctl, rs) in zip(axes[:, 0], by_ctl.items()):
        if rs:
            d = series[rs[0].name]
            ax.plot(d["t"], d["cross_track_error_m"] * 100.0, color=plotting.COLORS[ctl], lw=0.8)
            ax.set_title("Cross-track error over time, %s (%s)" % (ctl, rs[0].name))
        ax.set_xlabel("sim time (s)")
        ax.set_ylabel("cross-track error (cm)")
        ax.grid(alpha=0.3)
    plotting.save(fig, out_dir, "d_cte_over_time.png", report, "cross-track error over time")

    fig, axes = plotting.figure(ncols=2, width=4.8, height=3.8)
    for ax, (ctl, rs) in zip(axes[0], by_ctl.items()):
        values = np.concatenate([series[r.name]["cross_track_error_m"] for r in rs]) if rs else np.array([])
        values = values[np.isfinite(values)] * 100.0
        if values.size:
            ax.hist(values, bins=40, color=plotting.COLORS[ctl], alpha=0.8)
            ax.axvline(np.mean(values), color="k", lw=1.0, label="mean %.2f cm" % np.mean(values))
            ax.axvline(np.median(values), color="k", lw=1.0, ls="--", label="median %.2f cm" % np.median(values))
            ax.legend(fontsize=8)
        ax.set_title("Cross-track error distribution, %s" % ctl)
        ax.set_xlabel("cross-track error (cm)")
        ax.set_ylabel("steps")
    plotting.save(fig, out_dir, "d_cte_hist.png", report, "cross-track error histograms")

    rows_csv = []
    for n, d in sorted(series.items()):
        for s, t, e in zip(d["step"], d["t"], d["cross_track_error_m"]):
            rows_csv.append((n, int(s), float(t), float(e)))
    report.csv("d_cross_track.csv", ["run", "step", "t_s", "cross_track_error_m"], rows_csv)

    keys = [("cross_track_error_m.mean", "CTE mean (m)"), ("cross_track_error_m.median", "CTE median (m)"),
            ("cross_track_error_m.samples", "samples"), ("sim_time_s", "mission duration (s)"),
            ("coverage", "coverage"), ("path_length_m", "path (m)"), ("stop_reason", "stop"),
            ("collisions", "collisions")]
    rows = []
    for ctl, rs in by_ctl.items():
        for r in rs:
            d = series[r.name]
            rows.append([r.name, ctl] + [report.json_cell("D", r, k) for k, _ in keys] +
                        [stats.fmt(stats.mean(d["cross_track_error_m"])),
                         stats.fmt(stats.median(d["cross_track_error_m"]))])
    report.table("D", ["run", "controller"] + [h for _, h in keys] + ["bag: CTE mean", "bag: CTE median"], rows)
    if max(len(v) for v in by_ctl.values()) > 1:
        agg = keys[:2] + keys[3:6]
        report.p("Mean over the seeds ± 95 % CI:")
        report.table("D-mean", ["controller", "seeds"] + [h for _, h in agg],
                     [[ctl, len(rs)] + [report.agg_cell("D-mean", rs, k) for k, _ in agg]
                      for ctl, rs in by_ctl.items()])
    report.csv("d_table.csv", ["run", "controller"] + [k for k, _ in keys],
               [[r.name, ctl] + [stats.get_path(r.results, k) if r.results else None for k, _ in keys]
                for ctl, rs in by_ctl.items() for r in rs])
