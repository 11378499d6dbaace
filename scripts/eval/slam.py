"""A. SLAM vs naive odometry on the round_trip loop: error over time and the two maps side by
side (the report's Figs. 4-5)."""
import os

import numpy as np
import yaml

from . import bagdata, plotting, stats
from .runner import RunSpec


def specs(quick):
    common = {"world": "round_trip", "controller": "waypoints", "route": "round_trip", "seed": 1,
              "max_sim_time": 300}
    return [RunSpec("a_slam", dict(common, localization="pf"), save_map=True),
            RunSpec("a_odometry", dict(common, localization="odometry"), save_map=True)]


def _map_image(ax, run, data, title):
    with open(run.map_yaml) as f:
        meta = yaml.safe_load(f)
    img = bagdata.read_pgm(os.path.join(run.dir, meta["image"]))
    x0, y0 = meta["origin"][0], meta["origin"][1]
    h, w = img.shape
    ax.imshow(img, cmap="gray", vmin=0, vmax=255, origin="upper",
              extent=(x0, x0 + w * meta["resolution"], y0, y0 + h * meta["resolution"]))
    for key, label, color in (("truth", "true path", plotting.COLORS["truth"]),
                              ("pose", "estimate", plotting.COLORS["slam"])):
        track = data[key]
        if track:
            xy = np.array([track[s] for s in sorted(track)])
            ax.plot(xy[:, 0], xy[:, 1], color=color, lw=1.0, label=label)
    ax.set_title(title)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="lower right", fontsize=8)


def analyse(runs, report, out_dir):
    slam, odo = runs["a_slam"], runs["a_odometry"]
    report.h(2, "A. SLAM vs naive odometry (round_trip loop; report Figs. 4-5)")
    report.p("The robot drives the fixed loop of `config/routes/round_trip.yaml` twice, steering by "
             "its own estimate: once with particle-filter SLAM (`localization:=pf`), once with "
             "naive odometry (`localization:=odometry`). Error = |estimate - true position| per "
             "step, from the bag's `metrics` topic; the table is the results JSON.")
    data = {name: bagdata.read_run(r.bag_path, positions=True) for name, r in runs.items()
            if name.startswith("a_")}
    d = data["a_slam"]
    fig, ax = plotting.figure()
    ax = ax[0][0]
    ax.plot(d["t"], d["odometry_error_m"], color=plotting.COLORS["odometry"], label="naive odometry")
    ax.plot(d["t"], d["localization_error_m"], color=plotting.COLORS["slam"], label="SLAM (particle filter)")
    ax.set_xlabel("sim time (s)")
    ax.set_ylabel("position error (m)")
    ax.set_title("Localization error on the round_trip loop (seed %s)" % slam.args["seed"])
    ax.legend()
    ax.grid(alpha=0.3)
    plotting.save(fig, out_dir, "a_error_over_time.png", report, "SLAM vs odometry error over time")
    report.csv("a_error_over_time.csv", ["step", "t_s", "slam_error_m", "odometry_error_m"],
               [(int(s), float(t), float(a), float(b)) for s, t, a, b in
                zip(d["step"], d["t"], d["localization_error_m"], d["odometry_error_m"])])

    fig, axes = plotting.figure(ncols=2, width=5.5, height=5.0)
    _map_image(axes[0][0], odo, data["a_odometry"], "map built on naive odometry")
    _map_image(axes[0][1], slam, data["a_slam"], "map built on SLAM")
    plotting.save(fig, out_dir, "a_maps.png", report, "maps built by the two localization methods")

    rows = []
    for run in (slam, odo):
        rd = data[run.name]
        rows.append([run.name, run.args["localization"],
                     report.json_cell("A", run, "localization_error_m.mean"),
                     report.json_cell("A", run, "localization_error_m.rmse"),
                     report.json_cell("A", run, "localization_error_m.max"),
                     report.json_cell("A", run, "odometry_error_m.mean"),
                     report.json_cell("A", run, "odometry_error_m.max"),
                     report.json_cell("A", run, "steps"),
                     report.json_cell("A", run, "collisions"),
                     stats.fmt(stats.mean(rd["localization_error_m"])), len(rd["step"])])
    report.table("A", ["run", "localization", "estimate error mean (m)", "rmse (m)", "max (m)",
                       "odometry error mean (m)", "odometry max (m)", "steps", "collisions",
                       "bag: estimate error mean (m)", "bag: metrics msgs"], rows)
