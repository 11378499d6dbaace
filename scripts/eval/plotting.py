"""matplotlib (Agg) helpers: one style for every figure."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"kalman": "#1f77b4", "particle": "#ff7f0e", "hybrid": "#2ca02c", "fastslam": "#d62728",
          "entropy": "#1f77b4", "frontier": "#ff7f0e", "teleop": "#7f7f7f", "pd": "#1f77b4",
          "open_loop": "#d62728", "astar": "#1f77b4", "rrt": "#d62728", "slam": "#d62728",
          "odometry": "#1f3fbf", "truth": "#2ca02c"}


def figure(ncols=1, nrows=1, width=6.4, height=4.0):
    fig, axes = plt.subplots(nrows, ncols, figsize=(width * ncols, height * nrows), squeeze=False)
    return fig, axes


def save(fig, out_dir, name, report, caption):
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name), dpi=90)
    plt.close(fig)
    report.image(name, caption)
