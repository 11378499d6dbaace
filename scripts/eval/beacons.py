"""B. Beacon mapping: MSE per cycle for the four mappers and the report's table (overall, first
20 steps, after; mean and std) over several seeds with 95 % confidence intervals."""
import warnings

import numpy as np

from . import bagdata, plotting, stats
from .runner import RunSpec

MAPPERS = ("kalman", "particle", "hybrid", "fastslam")
SPLIT_STEP = 20  # the results JSON's split_step, the report's "first 20 steps"


def seeds(quick, count=None):
    return list(range(1, 1 + (count or (1 if quick else 10))))


def specs(quick, count=None):
    out = []
    for mapper in MAPPERS:
        for seed in seeds(quick, count):
            out.append(RunSpec("b_%s_s%d" % (mapper, seed),
                               {"world": "beacon_field", "controller": "waypoints",
                                "route": "beacon_field", "localization": "pf",
                                "beacon_mapper": mapper, "seed": seed, "max_sim_time": 300}))
    return out


def _periods(d):
    """Per-step beacon MSE of one run split as the report's table: {period: (mean, std)}."""
    ok = np.isfinite(d["beacon_mse_m2"])
    step, mse = d["step"][ok], d["beacon_mse_m2"][ok]
    parts = {"overall": mse, "first": mse[step < SPLIT_STEP], "after": mse[step >= SPLIT_STEP]}
    return {k: (stats.mean(v), stats.std(v)) for k, v in parts.items()}


def analyse(runs, report, out_dir):
    report.h(2, "B. Beacon mapping: kalman, particle, hybrid, fastslam (report Fig. 7 and table)")
    by_mapper = {m: [r for n, r in sorted(runs.items()) if n.startswith("b_%s_s" % m)] for m in MAPPERS}
    n_seeds = max(len(v) for v in by_mapper.values())
    report.p("Each mapper drives the fixed loop of `config/routes/beacon_field.yaml` (16 beacons) "
             "with particle-filter SLAM, %d seeds each. Beacon MSE = (1/m) sum_j min_i |mu_j - b_i|^2 "
             "over the m mapped beacons, every step (a cycle) from the bag's `metrics` topic; the "
             "first %d steps vs the rest as in the report's table. Mean over the seeds of each "
             "run's per-step mean and std, ± the 95 %% confidence interval of the mean over the "
             "seeds (Student t)." % (n_seeds, SPLIT_STEP))
    series, rows_csv, per_run = {}, [], {}
    for mapper, rs in by_mapper.items():
        for r in rs:
            d = bagdata.read_run(r.bag_path)
            series[r.name] = d
            per_run[r.name] = _periods(d)
            for s, v, m in zip(d["step"], d["beacon_mse_m2"], d["beacons_mapped"]):
                rows_csv.append((mapper, r.args["seed"], int(s), float(v), int(m)))
    report.csv("b_mse_per_cycle.csv", ["mapper", "seed", "step", "beacon_mse_m2", "beacons_mapped"], rows_csv)

    fig, ax = plotting.figure(width=7.5, height=4.5)
    ax = ax[0][0]
    for mapper, rs in by_mapper.items():
        if not rs:
            continue
        length = min(len(series[r.name]["step"]) for r in rs)
        stack = np.array([series[r.name]["beacon_mse_m2"][:length] for r in rs])
        t = series[rs[0].name]["t"][:length]
        # Before a run's first mapped beacon its MSE is NaN: an all-NaN column has no median.
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            med = np.nanmedian(stack, axis=0)
            lo, hi = np.nanpercentile(stack, 25, axis=0), np.nanpercentile(stack, 75, axis=0)
        ax.plot(t, med, color=plotting.COLORS[mapper], label=mapper)
        ax.fill_between(t, lo, hi, color=plotting.COLORS[mapper], alpha=0.2, lw=0)
    ax.set_yscale("log")
    ax.set_xlabel("sim time (s)  [one cycle = one 0.1 s step]")
    ax.set_ylabel("beacon MSE (m$^2$)")
    ax.set_title("Beacon MSE per cycle, median and quartiles over %d seeds" % n_seeds)
    ax.legend()
    ax.grid(alpha=0.3, which="both")
    plotting.save(fig, out_dir, "b_mse_per_cycle.png", report, "beacon MSE per cycle")

    header = ["mapper", "seeds", "overall MSE (m^2)", "overall std", "first %d MSE" % SPLIT_STEP,
              "first std", "after MSE", "after std"]
    rows, rows_csv = [], []
    for mapper, rs in by_mapper.items():
        row, csv_row = [mapper, len(rs)], [mapper, len(rs)]
        for period in ("overall", "first", "after"):
            means = [per_run[r.name][period][0] for r in rs]
            stds = [per_run[r.name][period][1] for r in rs]
            row += [stats.fmt_ci(stats.mean(means), stats.ci95(means)), stats.fmt(stats.mean(stds))]
            csv_row += [stats.mean(means), stats.ci95(means), stats.mean(stds)]
        rows.append(row)
        rows_csv.append(csv_row)
    report.p("**Beacon MSE per cycle (from the bags)**")
    report.table("B-bag", header, rows)
    report.csv("b_table.csv", ["mapper", "seeds"] + ["%s_%s" % (p, q) for p in ("overall", "first", "after")
                                                      for q in ("mse_mean", "mse_ci95", "std_mean")], rows_csv)

    report.p("**From the results JSON** (mean over the seeds ± 95 %% CI): localization error overall, "
             "first %d steps and after (`localization_error_m`), final beacon MSE and counts "
             "(`beacons`)." % SPLIT_STEP)
    keys = [("localization_error_m.mean", "loc. error (m)"),
            ("localization_error_m.first_20_steps.mean", "first 20 (m)"),
            ("localization_error_m.after_20_steps.mean", "after 20 (m)"),
            ("beacons.mse_m2", "final beacon MSE (m^2)"),
            ("beacons.mapped", "mapped"), ("beacons.missed", "missed"), ("beacons.spurious", "spurious")]
    rows = []
    for mapper, rs in by_mapper.items():
        rows.append([mapper, len(rs)] + [report.agg_cell("B-json", rs, k) for k, _ in keys])
    report.table("B-json", ["mapper", "seeds"] + [h for _, h in keys], rows)
    per_run_rows = []
    for mapper, rs in by_mapper.items():
        for r in rs:
            per_run_rows.append([r.name] + [report.json_cell("B-runs", r, k) for k, _ in keys] +
                                [stats.fmt(per_run[r.name]["overall"][0]),
                                 stats.fmt(stats.mean(series[r.name]["localization_error_m"]))])
    report.p("Per run (results JSON; the last two columns are from the bag):")
    report.table("B-runs", ["run"] + [h for _, h in keys] + ["bag: MSE overall", "bag: loc. error"],
                 per_run_rows)
