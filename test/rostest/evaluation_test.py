#!/usr/bin/env python3
"""The quick evaluation (scripts/evaluate.py --quick) end to end: it produces every plot and
table, the plots are real images, and the numbers in report.md and the CSV tables are the
results JSON of the same runs (checked here independently of the evaluation's own code: key
paths, formatting and the mean / 95 % CI are recomputed from each run's results.json), and each
bag's metrics agree with its results JSON.
Experiment C also gets a short scripted keyboard teleop bag (scripts/make_teleop_bag.py, tmux),
labelled so, whose row in the teleop-vs-autonomous table is its bag and its own results JSON."""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import rosbag  # noqa: E402
import rospkg  # noqa: E402

PLOTS = ["a_error_over_time.png", "a_maps.png", "b_mse_per_cycle.png", "c_entropy.png", "c_coverage.png",
         "d_cte_over_time.png", "d_cte_hist.png", "e_planners.png"]
TABLES = ["a_error_over_time.csv", "b_mse_per_cycle.csv", "b_table.csv", "c_entropy_coverage.csv",
          "c_table.csv", "d_cross_track.csv", "d_table.csv", "e_planner_queries.csv", "e_table.csv",
          "runs.csv", "consistency.csv"]
REPORT_TABLES = ["A", "B-bag", "B-json", "B-runs", "C", "C-mean", "D", "E", "runs", "consistency"]
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 9: 2.262}


def lookup(data, path):
    # "a.b.[0.9]" -> data["a"]["b"]["0.9"]
    keys, rest = [], path
    while rest:
        if rest.startswith("["):
            end = rest.index("]")
            keys.append(rest[1:end])
            rest = rest[end + 2:]
        else:
            head, _, rest = rest.partition(".")
            keys.append(head)
    for k in keys:
        if data is None:
            return None
        data = data[k]
    return data


def text_of(v):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    if isinstance(v, str):
        return v
    if isinstance(v, int) and not isinstance(v, bool):
        return str(v)
    return "%.4g" % v


def mean_ci_text(values):
    v = [float(x) for x in values if x is not None]
    if not v:
        return "-"
    m = sum(v) / len(v)
    if len(v) < 2:
        return text_of(m)
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return "%s ± %s" % (text_of(m), text_of(T975[len(v) - 1] * s / math.sqrt(len(v))))


def report_tables(text):
    tables, name = {}, None
    for line in text.splitlines():
        if line.startswith("<!-- table: "):
            name = line[len("<!-- table: "):-len(" -->")]
            tables[name] = []
        elif name is not None and line.startswith("|"):
            tables[name].append([c.strip() for c in line.strip().strip("|").split("|")])
        elif name is not None and not line.startswith("|"):
            name = None
    return tables


sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import ee_runs  # noqa: E402

DT_S = ee_runs.package_config("simulator.yaml")["dt_s"]  # step k is at k dt_s in the results
TELEOP_PLAN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "teleop_short_plan.txt")


def make_teleop_bag(out):
    """A short scripted keyboard teleop of the default world (scripts/make_teleop_bag.py, the
    keys of test/data/teleop_short_plan.txt sent to teleop_keyboard under tmux), into out/teleop:
    its bag path (kept when EE_EVALUATION_REUSE's folder already has it)."""
    bag = os.path.join(out, "teleop", "teleop.bag")
    if not os.path.exists(bag):
        script = os.path.join(rospkg.RosPack().get_path("entropy_explorer"), "scripts", "make_teleop_bag.py")
        p = subprocess.run(["/usr/bin/python3", script, "--plan", TELEOP_PLAN, "--out", os.path.dirname(bag)],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
        print(p.stdout.decode(errors="replace"))
    return bag


def metrics_of(bag_path):
    """{step: Metrics} of a bag's metrics topic."""
    with rosbag.Bag(bag_path) as bag:
        return {m.step: m for _, m, _ in bag.read_messages(
            connection_filter=lambda topic, *_: topic.lstrip("/") == "metrics")}


class QuickEvaluation(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = tempfile.mkdtemp(prefix="ee_evaluation_")
        script = os.path.join(rospkg.RosPack().get_path("entropy_explorer"), "scripts", "evaluate.py")
        # EE_EVALUATION_REUSE=DIR checks an earlier quick evaluation's folder (its runs are kept).
        reuse = os.environ.get("EE_EVALUATION_REUSE")
        args = ["--reuse", "--out", reuse] if reuse else ["--out", cls.out]
        if reuse:
            cls.out = reuse
        cls.teleop_bag = make_teleop_bag(cls.out)
        args += ["--teleop-bag", cls.teleop_bag]
        p = subprocess.run(["/usr/bin/python3", script, "--quick"] + args, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, timeout=900)
        cls.code, cls.log = p.returncode, p.stdout.decode(errors="replace")
        print(cls.log)
        path = os.path.join(cls.out, "numbers.json")
        cls.numbers = json.load(open(path)) if os.path.exists(path) else None
        path = os.path.join(cls.out, "report.md")
        cls.report = open(path).read() if os.path.exists(path) else ""
        cls.tables = report_tables(cls.report)

    def results(self, run):
        with open(os.path.join(self.out, "runs", run, "results.json")) as f:
            return json.load(f)

    def test_runs_and_analyses_succeed(self):
        self.assertEqual(self.code, 0, self.log[-4000:])
        self.assertIsNotNone(self.numbers)
        self.assertEqual(self.numbers["failed_runs"], [])
        self.assertEqual(self.numbers["failed_experiments"], [])

    def test_numbers_json_carries_its_provenance(self):
        """What `make readme-numbers` needs: kind, commit, UTC date, machine, command."""
        sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("entropy_explorer"), "scripts"))
        import readme_numbers
        doc = readme_numbers.load_numbers(os.path.join(self.out, "numbers.json"), "evaluate")
        self.assertIn("--quick", doc["provenance"]["command"])
        self.assertEqual(doc["provenance"]["machine"]["nproc"], len(os.sched_getaffinity(0)))
        self.assertRegex(doc["provenance"]["commit"], r"^([0-9a-f]{4,40}(-dirty)?|unknown)$")

    def test_every_plot_is_a_non_blank_image(self):
        for name in PLOTS:
            path = os.path.join(self.out, name)
            self.assertTrue(os.path.exists(path), name)
            self.assertIn("](%s)" % name, self.report, name)
            img = matplotlib.image.imread(path)
            self.assertGreaterEqual(img.shape[0], 200, name)
            self.assertGreaterEqual(img.shape[1], 200, name)
            rgb = img[:, :, :3]
            # A plot has axes, text and curves: a real share of pixels is not background white.
            dark = (rgb.sum(axis=2) < 2.4).mean()
            self.assertGreater(dark, 0.005, "%s looks blank (%.4f non-white)" % (name, dark))
            self.assertGreater(len({tuple(p) for p in rgb[::7, ::7].reshape(-1, 3).tolist()}), 8, name)

    def test_every_table_exists_with_rows(self):
        for name in TABLES:
            with open(os.path.join(self.out, name)) as f:
                rows = list(csv.reader(f))
            self.assertGreaterEqual(len(rows), 2, name)
        for name in REPORT_TABLES:
            self.assertIn(name, self.tables, name)
            self.assertGreaterEqual(len(self.tables[name]), 3, name)  # header, rule, a row

    def test_report_numbers_are_the_results_json(self):
        self.assertGreater(len(self.numbers["numbers"]), 50)
        for entry in self.numbers["numbers"]:
            table = self.tables[entry["table"]]
            if "run" in entry:
                expected = text_of(lookup(self.results(entry["run"]), entry["key"]))
                rows = [r for r in table if r[0] == entry["run"]]
                self.assertEqual(len(rows), 1, entry)
            else:
                expected = mean_ci_text([lookup(self.results(r), entry["key"]) for r in entry["runs"]])
                rows = table
            self.assertEqual(entry["text"], expected, entry)
            self.assertTrue(any(expected in row for row in rows), (entry, rows))

    def test_runs_csv_is_the_results_json(self):
        with open(os.path.join(self.out, "runs.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), len(self.numbers["runs"]))
        for row in rows:
            data = self.results(row["run"])
            for key, cell in row.items():
                if key == "run":
                    continue
                value = lookup(data, key)
                if value is None:
                    self.assertEqual(cell, "", (row["run"], key))
                elif isinstance(value, str):
                    self.assertEqual(cell, value, (row["run"], key))
                else:
                    self.assertEqual(float(cell), float(value), (row["run"], key))

    def test_bags_agree_with_the_results_json(self):
        with open(os.path.join(self.out, "consistency.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual({r["run"] for r in rows}, set(self.numbers["runs"]))
        for r in rows:
            route = self.numbers["runs"][r["run"]]["args"].get("controller") == "waypoints"
            if route and r["equal"] == "last_step_missing":
                # The route follower ends the launch; the last steps' metrics may miss the bag
                # (usually 1-3; the off-ring metrics nodelet has been seen 173 steps behind).
                # The steps present must still be 0..n-1 without a hole (evaluate.py checks).
                if r["key"] == "steps":
                    self.assertGreaterEqual(int(r["results_json"]) - int(r["bag"]), 1, r)
                    self.assertGreater(int(r["bag"]), 0.5 * int(r["results_json"]), r)
                continue
            self.assertEqual(r["equal"], "True", r)
        # And read one exploration bag here: one metrics message per step of the results JSON.
        run = next(n for n in sorted(self.numbers["runs"]) if n.startswith("c_"))
        with rosbag.Bag(os.path.join(self.out, "runs", run, "run.bag")) as bag:
            steps = [m.step for _, m, _ in bag.read_messages(
                connection_filter=lambda topic, *_: topic.lstrip("/") == "metrics")]
        self.assertEqual(sorted(set(steps)), list(range(self.results(run)["steps"])))

    # --- D: PD vs open loop on the same fixed routes ---------------------------------------

    def d_runs(self):
        return {n: v for n, v in self.numbers["runs"].items() if n.startswith("d_")}

    def bag_route(self, run):
        """(plans, per-step CTE by step, command speeds by step) of a D run's bag."""
        plans, cte, speed = [], {}, {}
        with rosbag.Bag(os.path.join(self.out, "runs", run, "run.bag")) as bag:
            for topic, m, _ in bag.read_messages(connection_filter=lambda topic, *_: topic.lstrip("/") in (
                    "plan", "metrics", "cmd_vel_stamped")):
                name = topic.lstrip("/")
                if name == "plan":
                    plans.append([(p.pose.position.x, p.pose.position.y) for p in m.poses])
                elif name == "metrics":
                    cte[int(m.step)] = m.cross_track_error_m
                else:
                    step = int(round((m.header.stamp.to_sec() - 1.0) / 0.1))
                    speed[step] = math.hypot(m.twist.linear.x, m.twist.linear.y)
        return plans, cte, speed

    def test_d_both_laws_drive_the_same_route_with_the_same_noise(self):
        import yaml
        runs = self.d_runs()
        pairs = {}
        for name, info in runs.items():
            args = info["args"]
            self.assertEqual(args["controller"], "waypoints", name)
            self.assertEqual(args["route"], args["world"], name)
            results = self.results(name)
            self.assertEqual(results["config"]["controller"], "waypoints", name)
            self.assertEqual(results["config"]["route_controller"], args["route_controller"], name)
            pairs.setdefault((args["route"], args["seed"]), {})[args["route_controller"]] = name
        self.assertGreaterEqual(len(pairs), 2)  # quick: the default route, 2 seeds
        share = rospkg.RosPack().get_path("entropy_explorer")
        for (route, seed), by_law in pairs.items():
            self.assertEqual(set(by_law), {"pd", "open_loop"}, (route, seed))
            a, b = (self.numbers["runs"][by_law[law]]["args"] for law in ("pd", "open_loop"))
            self.assertEqual({k: v for k, v in a.items() if k != "route_controller"},
                             {k: v for k, v in b.items() if k != "route_controller"})
            with open(os.path.join(share, "config", "routes", route + ".yaml")) as f:
                spec = yaml.safe_load(f)
            waypoints = [tuple(map(float, w)) for w in spec["waypoints"]] * int(spec.get("loops", 1))
            with open(os.path.join(share, "config", "worlds", route + ".yaml")) as f:
                start = tuple(map(float, yaml.safe_load(f)["start"]))
            driven = {}
            for law, run in by_law.items():
                plans, _, _ = self.bag_route(run)
                # The route, then an empty plan once the route is complete.
                self.assertEqual(len(plans), 2, run)
                self.assertEqual(plans[1], [], run)
                # The robot's first estimated position (the particles start around the world's
                # start with 0.05 m std; the bag may begin a few steps later), then the route
                # file's waypoints.
                self.assertLess(math.dist(plans[0][0], start), 0.1, run)
                self.assertEqual(plans[0][1:], waypoints, run)
                driven[law] = plans[0]
            # Same seed: same start estimate (no command has acted yet), so the very same path.
            self.assertEqual(driven["pd"], driven["open_loop"], (route, seed))

    def test_d_cross_track_statistics_and_mission_times(self):
        import numpy as np
        per_run = {}
        for name, info in sorted(self.d_runs().items()):
            results = self.results(name)
            _, cte, speed = self.bag_route(name)
            cte_json = results["cross_track_error_m"]
            steps = sorted(speed)
            moving = [s for s in steps if speed[s] > 0.0]
            self.assertTrue(moving, name)
            self.assertGreater(steps[-1], moving[-1], name + " ended still moving")
            mission = (moving[-1] + 1) * 0.1
            # The plan is cleared from the step after the robot stood at the end: one sample per
            # step of the mission plus the final position.
            self.assertEqual(cte_json["samples"], moving[-1] + 2, name)
            finite = [cte[s] for s in sorted(cte) if math.isfinite(cte[s])]
            if len(finite) == cte_json["samples"]:  # the bag may miss a route run's last steps
                self.assertAlmostEqual(cte_json["mean"], float(np.mean(finite)), places=9)
                self.assertAlmostEqual(cte_json["median"], float(np.median(finite)), places=9)
                self.assertAlmostEqual(cte_json["p95"], float(np.percentile(finite, 95)), places=9)
            self.assertLessEqual(cte_json["median"], cte_json["p95"], name)
            per_run[name] = {"args": info["args"], "mean": cte_json["mean"], "median": cte_json["median"],
                             "p95": cte_json["p95"], "mission": mission}
        with open(os.path.join(self.out, "d_table.csv")) as f:
            table = {r["run"]: r for r in csv.DictReader(f)}
        self.assertEqual(set(table), set(per_run))
        for name, v in per_run.items():
            self.assertAlmostEqual(float(table[name]["cross_track_error_m.p95"]), v["p95"], places=12)
            self.assertAlmostEqual(float(table[name]["mission_time_s"]), v["mission"], places=9)

        def mean_ci(values):
            m = sum(values) / len(values)
            s = math.sqrt(sum((x - m) ** 2 for x in values) / (len(values) - 1))
            return m, T975[len(values) - 1] * s / math.sqrt(len(values))

        with open(os.path.join(self.out, "d_summary.csv")) as f:
            summary = list(csv.DictReader(f))
        with open(os.path.join(self.out, "d_paired.csv")) as f:
            paired = {r["route"]: r for r in csv.DictReader(f)}
        routes = {v["args"]["route"] for v in per_run.values()}
        self.assertEqual({(r["route"], r["controller"]) for r in summary},
                         {(route, law) for route in routes for law in ("pd", "open_loop")})
        keys = {"cross_track_error_m.mean": "mean", "cross_track_error_m.median": "median",
                "cross_track_error_m.p95": "p95", "mission_time_s": "mission"}
        for row in summary:
            rs = [v for v in per_run.values() if v["args"]["route"] == row["route"]
                  and v["args"]["route_controller"] == row["controller"]]
            self.assertEqual(int(row["seeds"]), len(rs))
            for column, key in keys.items():
                m, half = mean_ci([v[key] for v in rs])
                self.assertAlmostEqual(float(row[column + "_mean"]), m, places=9, msg=(row, column))
                self.assertAlmostEqual(float(row[column + "_ci95"]), half, places=9, msg=(row, column))
        for route in routes:
            by = {(v["args"]["route_controller"], v["args"]["seed"]): v for v in per_run.values()
                  if v["args"]["route"] == route}
            seeds = sorted({seed for _, seed in by})
            for column, key in keys.items():
                m, half = mean_ci([by[("open_loop", s)][key] - by[("pd", s)][key] for s in seeds])
                self.assertAlmostEqual(float(paired[route][column + "_diff_mean"]), m, places=9)
                self.assertAlmostEqual(float(paired[route][column + "_diff_ci95"]), half, places=9)
        for name in ("D-mean", "D-paired"):
            self.assertIn(name, self.tables)
        self.assertEqual(len(self.tables["D-mean"]) - 2, len(summary))
        self.assertIn("](d_paths.png)", self.report)
        self.assertGreater(os.path.getsize(os.path.join(self.out, "d_paths.png")), 10000)

    def test_teleop_is_the_scripted_keyboard_teleop(self):
        # The bag says who drove it, and the report and the plot legend take that label.
        with rosbag.Bag(self.teleop_bag) as bag:
            drivers = [m.data for _, m, _ in bag.read_messages(topics=["/teleop/driver"])]
        self.assertEqual(len(drivers), 1)
        self.assertTrue(drivers[0].startswith("scripted keyboard teleop: plan "), drivers)
        self.assertIn("driven by %s" % drivers[0], self.report)
        self.assertEqual(self.tables["C-teleop"][2][0], "scripted keyboard teleop")

    def test_teleop_row_is_the_bag_and_its_results_json(self):
        # Recomputed here from the teleop bag's metrics, and checked against the results JSON
        # the teleop run's metrics nodelet wrote: one metrics message per step, the same final
        # entropy, the same first step at 90 % coverage.
        self.assertIn("C-teleop", self.tables)
        m = metrics_of(self.teleop_bag)
        steps = sorted(m)
        self.assertEqual(steps, list(range(len(steps))))
        with open(os.path.join(os.path.dirname(self.teleop_bag), "results.json")) as f:
            results = json.load(f)
        self.assertEqual(results["steps"], len(steps))
        self.assertEqual(results["stop_reason"], "max_sim_time")
        self.assertEqual(results["config"]["controller"], "teleop_keyboard")
        final = m[steps[-1]].normalized_entropy
        self.assertEqual(final, results["normalized_entropy"]["final"])
        t90 = next((s * DT_S for s in steps if m[s].coverage >= 0.9), None)
        self.assertEqual(text_of(t90), text_of(results["time_to_coverage_s"]["0.9"]))
        row = self.tables["C-teleop"][2]
        self.assertEqual(row[1:5], ["1 (bag)", text_of(final), text_of(t90), text_of(steps[-1] * DT_S)])
        with open(os.path.join(self.out, "c_teleop.csv")) as f:
            csv_row = next(csv.DictReader(f))
        self.assertEqual(float(csv_row["final_normalized_entropy"]), final)

    def test_teleop_bag_has_an_autonomous_runs_topics(self):
        # teleop.launch records what explore.launch records, but for the topics of the stages
        # the keyboard replaces; and it adds who drove.
        replaced = {"exploration/goal", "exploration/status", "plan", "planner/status", "cmd_vel_stamped"}

        def topics(path):
            with rosbag.Bag(path) as bag:
                return {t.lstrip("/") for t, i in bag.get_type_and_topic_info().topics.items() if i.message_count}
        run = next(n for n in sorted(self.numbers["runs"]) if n.startswith("c_"))
        autonomous = topics(os.path.join(self.out, "runs", run, "run.bag"))
        self.assertTrue(replaced <= autonomous, autonomous)
        self.assertEqual(topics(self.teleop_bag), (autonomous - replaced) | {"teleop/driver"})

    def test_autonomous_entropy_at_the_teleop_end_is_their_bags(self):
        t_end = max(metrics_of(self.teleop_bag)) * DT_S
        header = self.tables["C-teleop"][0]
        self.assertEqual(header[-1], "bag: entropy at %s s" % text_of(t_end))
        for row in self.tables["C-teleop"][3:]:
            selector = row[0].split(" ")[0]
            runs = [n for n in self.numbers["runs"] if n.startswith("c_%s_s" % selector)]
            self.assertTrue(runs, row)
            values = []
            for run in runs:
                m = metrics_of(os.path.join(self.out, "runs", run, "run.bag"))
                values.append(m[max(s for s in m if s * DT_S <= t_end + 1e-9)].normalized_entropy)
            self.assertEqual(row[-1], text_of(sum(values) / len(values)), row)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("entropy_explorer", "evaluation", QuickEvaluation)
