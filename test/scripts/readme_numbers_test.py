#!/usr/bin/env python3
"""README.md's measured sections against doc/numbers/*.json, and scripts/readme_numbers.py and
scripts/provenance.py themselves: a section regenerated in memory must equal the README's; a
changed number in a numbers.json makes the check fail; bad markers, a missing or malformed
numbers.json and figures that do not fit give an error naming the file and what is wrong; the
newest numbers.json of a kind under runs/ is the one taken; provenance marks a dirty tree;
compare_selectors.py and soak.py (with stand-in runs) write a numbers.json that renders what
they printed. No ROS master; /usr/bin/python3 (the sweeps' modules are imported)."""
import contextlib
import copy
import datetime
import io
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import compare_selectors  # noqa: E402
import ee_runs  # noqa: E402
import provenance  # noqa: E402
import readme_numbers  # noqa: E402
import soak  # noqa: E402
import summarize_run  # noqa: E402
from readme_numbers import NumbersError  # noqa: E402

SCRIPT = os.path.join(ROOT, "scripts", "readme_numbers.py")
WHEN = datetime.datetime(2026, 12, 21, 5, 40, 12, tzinfo=datetime.timezone.utc)
PROV = {"commit": "abc1234", "date_utc": "2026-12-21T05:40:12Z",
        "machine": {"nproc": 2, "arch": "x86_64"}, "command": "scripts/run.sh"}

RUN_FIGURES = {"bag": "runs/x/run.bag", "steps_recorded": 2172, "sim_first_s": 1.0, "sim_last_s": 218.1,
               "collisions": 0, "path_length_m": 108.8874, "rejected_commands": 0, "watchdog_resends": 0,
               "watchdog_advances": 0, "odometry_error_m": {"final": 0.525, "mean": 0.178, "max": 0.569},
               "slam_error_m": {"final": 0.085, "mean": 0.069, "max": 0.128}, "world": "default",
               "seed": 0, "stop_reason": "no_candidates", "sim_time_s": 217.0, "real_time_factor": 4.998,
               "coverage": 1.0, "time_to_coverage_s": {"0.9": 147, "0.95": 189, "0.99": 191},
               "beacons": {"true": 12, "mapped": 12, "spurious": 0}}


def compare_figures():
    rows = []
    for sel, base in (("frontier", 80.0), ("entropy_gain", 60.0)):
        for seed in (0, 1):
            t = base + 10 * seed
            rows.append({"world": "default", "selector": sel, "seed": seed, "_time": t, "_path": 0.7 * t,
                         "stop_reason": "no_candidates", "collisions": seed})
    f = compare_selectors.table_figures(rows, ["default"], ["frontier", "entropy_gain"], 0.95)
    f.update({"seeds": "0-1", "worlds": ["default"], "selectors": ["frontier", "entropy_gain"],
              "max_sim_time_s": 600.0, "extra": "", "runs": 4, "wall_s": 91.7, "jobs": 2,
              "missing_runs": []})
    return f


SOAK_FIGURES = {"n": 2, "seed": 1, "jobs": 2, "wall_s": 40.2,
                "counts": {"crash": 0, "hang": 0, "collision_while_held": 0, "diverged": 1, "early_stop": 0},
                "failures": [{"kind": "diverged", "run": "soak001", "reproduce": "roslaunch x"}]}

README = """# title

Text before, naming `<!-- numbers:run begin -->` inside a line.

<!-- numbers:run begin -->
stale text
<!-- numbers:run end -->

Between.

<!-- numbers:compare begin -->
<!-- numbers:compare end -->

Text after.
"""


class Fixture(unittest.TestCase):
    """A temporary checkout: README.md, doc/numbers/, runs/."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.readme = os.path.join(self.dir, "README.md")
        self.numbers = os.path.join(self.dir, "doc", "numbers")
        self.runs = os.path.join(self.dir, "runs")
        os.makedirs(self.numbers)
        os.makedirs(self.runs)
        self.write_readme(README)
        self.write(os.path.join(self.numbers, "run.json"), "run", RUN_FIGURES)
        self.write(os.path.join(self.numbers, "compare.json"), "compare", compare_figures())
        self.log = []

    def tearDown(self):
        self.tmp.cleanup()

    def write_readme(self, text):
        with open(self.readme, "w") as f:
            f.write(text)

    def read_readme(self):
        with open(self.readme) as f:
            return f.read()

    def write(self, path, kind, figures, prov=None):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        provenance.write_numbers(path, kind, dict(prov or PROV), figures)
        return path

    def edit_json(self, path, change):
        with open(path) as f:
            doc = json.load(f)
        change(doc)
        with open(path, "w") as f:
            json.dump(doc, f)

    def update(self, sources=()):
        return readme_numbers.update(self.readme, self.numbers, self.runs, list(sources), log=self.log.append)

    def check(self):
        return readme_numbers.check(self.readme, self.numbers)

    def assertError(self, fn, *fragments):
        with self.assertRaises(NumbersError) as cm:
            fn()
        for fragment in fragments:
            self.assertIn(fragment, str(cm.exception))
        return str(cm.exception)


class ShippedReadme(unittest.TestCase):
    def test_readme_sections_equal_what_doc_numbers_generates(self):
        readme = os.path.join(ROOT, "README.md")
        with open(readme) as f:
            kinds = readme_numbers.parse_sections(f.read(), readme)
        self.assertLessEqual({"run", "compare", "bench"}, set(kinds),
                             "README.md lost its run, compare or bench section")
        diff = readme_numbers.check(readme, os.path.join(ROOT, "doc", "numbers"))
        self.assertEqual(diff, "", "README.md differs from doc/numbers (run `make readme-numbers`):\n" + diff)


class Generate(Fixture):
    def test_sections_regenerated_text_outside_kept_and_check_agrees(self):
        self.assertNotEqual(self.check(), "", "a stale section passed the check")
        self.assertTrue(self.update())
        text = self.read_readme()
        self.assertNotIn("stale text", text)
        for kept in ("# title\n\nText before, naming `<!-- numbers:run begin -->` inside a line.\n\n"
                     "<!-- numbers:run begin -->\n", "\nBetween.\n",
                     "<!-- numbers:compare end -->\n\nText after.\n"):
            self.assertIn(kept, text)
        self.assertIn("steps recorded:   2172 (sim 1.0 s .. 218.1 s)", text)
        self.assertIn("path length:      108.89 m", text)
        self.assertIn("beacons:          12 of 12 mapped, 0 spurious", text)
        self.assertIn("| default | entropy_gain | 2 | 2 | 65.0 ± 7.1 | 45.5 ± 4.9 | 0.76 (n=2) |", text)
        self.assertEqual(self.check(), "")
        self.assertFalse(self.update(), "a second update changed an up-to-date README")

    def test_each_section_states_commit_date_machine_and_command(self):
        self.update()
        text = self.read_readme()
        head = ("Measured at commit `abc1234` on 2026-12-21 05:40 UTC (2 cores, x86_64) with "
                "`scripts/run.sh`; generated by `make readme-numbers` from `%s`."
                % os.path.join(self.numbers, "run.json"))
        self.assertIn(head, text)
        self.assertEqual(text.count("Measured at commit `abc1234`"), 2)

    def test_a_changed_number_fails_the_check(self):
        self.update()
        path = os.path.join(self.numbers, "run.json")
        self.edit_json(path, lambda d: d["figures"].update(collisions=3))
        diff = self.check()
        self.assertIn("-collisions:       0", diff)
        self.assertIn("+collisions:       3", diff)

    def test_a_changed_compare_figure_fails_the_check(self):
        self.update()
        path = os.path.join(self.numbers, "compare.json")
        self.edit_json(path, lambda d: d["figures"]["groups"][1]["time_s"].update(mean=61.0))
        self.assertIn("61.0 ± 7.1", self.check())

    def test_a_changed_commit_fails_the_check(self):
        self.update()
        self.edit_json(os.path.join(self.numbers, "compare.json"),
                       lambda d: d["provenance"].update(commit="def5678-dirty"))
        self.assertIn("+Measured at commit `def5678-dirty`", self.check())

    def test_soak_and_evaluate_sections(self):
        self.write_readme(README + "<!-- numbers:soak begin -->\n<!-- numbers:soak end -->\n"
                          "<!-- numbers:evaluate begin -->\n<!-- numbers:evaluate end -->\n")
        self.write(os.path.join(self.numbers, "soak.json"), "soak", SOAK_FIGURES)
        numbers = [{"table": "C", "run": "c_entropy_s1", "key": "coverage", "text": "0.99"}]
        for sel, cov, t95 in (("entropy", "0.98 ± 0.01", "119 ± 9"), ("frontier", "0.97 ± 0.02", "70 ± 4")):
            runs = ["c_%s_s%d" % (sel, i) for i in (1, 2, 3)]
            numbers += [{"table": "C-mean", "runs": runs, "key": "coverage", "agg": "mean_ci95", "text": cov},
                        {"table": "C-mean", "runs": runs, "key": "time_to_coverage_s.[0.95]",
                         "agg": "mean_ci95", "text": t95}]
        numbers.append({"table": "D-mean", "runs": ["d_pd_s1"], "key": "collisions", "agg": "mean_ci95",
                        "text": "0"})
        evaluate = {"schema": 1, "kind": "evaluate", "provenance": PROV, "mode": "quick", "wall_time_s": 140.4,
                    "runs": {"c_a": {}, "c_b": {}}, "failed_runs": [], "failed_experiments": [],
                    "numbers": numbers}
        path = os.path.join(self.numbers, "evaluate.json")
        with open(path, "w") as f:
            json.dump(evaluate, f)
        self.update()
        text = self.read_readme()
        self.assertIn("diverged:              1\n", text)
        self.assertIn("diverged soak001: roslaunch x", text)
        self.assertIn("quick mode, 2 runs (0 failed), 140 s wall.", text)
        self.assertIn("| C-mean | `coverage` | `time_to_coverage_s.[0.95]` |\n|---|---|---|\n"
                      "| c_entropy (3 runs) | 0.98 ± 0.01 | 119 ± 9 |\n"
                      "| c_frontier (3 runs) | 0.97 ± 0.02 | 70 ± 4 |\n", text)
        self.assertIn("| D-mean | `collisions` |\n|---|---|\n| d_pd_s1 | 0 |\n", text)
        self.assertNotIn("| 0.99 |", text, "a single run's cell is not an aggregate")
        evaluate["numbers"] = numbers[:1]
        with open(path, "w") as f:
            json.dump(evaluate, f)
        self.assertError(self.check, path, "figures do not fit the evaluate section",
                         "no mean_ci95 entries")


def bench_figures():
    """A make bench numbers.json's figures: two programs, one pair named in BENCH_BASELINES (in
    different time units), counters, a benchmark without counters."""
    return {"failed_programs": [], "programs": [
        {"program": "particle_filter_bench", "context": {"num_cpus": 2, "library_build_type": "debug"},
         "benchmarks": [
             {"name": "BM_ParticleFilter_UpdateLidar", "real_time": 250.31, "cpu_time": 244.0,
              "time_unit": "us", "iterations": 2870, "counters": {"items_per_second": 4.1e6}},
             {"name": "BM_ParticleFilter_UpdateLidarNaive", "real_time": 71.04, "cpu_time": 70.1,
              "time_unit": "ms", "iterations": 10, "counters": {}}]},
        {"program": "lidar_bench", "context": {},
         "benchmarks": [
             {"name": "BM_Simulator_Step", "real_time": 27612.3, "cpu_time": 27500.0, "time_unit": "ns",
              "iterations": 25000, "counters": {"rays_per_s": 3.73e6, "beams": 120.0, "share": 0.0317}}]}]}


BENCH_PROV = dict(PROV, command="make bench")


class BenchSection(Fixture):
    """The bench kind: bench-results/numbers.json (scripts/bench_numbers.py) as one table."""

    def setUp(self):
        super().setUp()
        self.write_readme(README + "<!-- numbers:bench begin -->\n<!-- numbers:bench end -->\n")
        self.bench = self.write(os.path.join(self.numbers, "bench.json"), "bench", bench_figures(), BENCH_PROV)

    def test_renders_one_table_of_both_programs_with_counters_and_baseline_ratio(self):
        self.assertTrue(self.update())
        text = self.read_readme()
        self.assertIn("Measured at commit `abc1234` on 2026-12-21 05:40 UTC (2 cores, x86_64) with `make bench`; "
                      "generated by `make readme-numbers` from `%s`." % self.bench, text)
        self.assertIn("3 benchmarks of 2 programs", text)
        self.assertIn(
            "| program | benchmark | CPU time | real time | counters | vs baseline |\n|---|---|---|---|---|---|\n"
            "| particle_filter_bench | `BM_ParticleFilter_UpdateLidar` | 244 us | 250 us | items_per_second 4.10 M "
            "| 287x `BM_ParticleFilter_UpdateLidarNaive` |\n"
            "| particle_filter_bench | `BM_ParticleFilter_UpdateLidarNaive` | 70.1 ms | 71.0 ms |  |  |\n"
            "| lidar_bench | `BM_Simulator_Step` | 27500 ns | 27612 ns | beams 120, rays_per_s 3.73 M, share 0.0317 |  |\n"
            "\n<!-- numbers:bench end -->", text)
        self.assertNotIn("failed", text)
        self.assertEqual(self.check(), "")

    def test_a_changed_number_fails_the_check(self):
        self.update()
        self.edit_json(self.bench, lambda d: d["figures"]["programs"][1]["benchmarks"][0].update(cpu_time=31000.0))
        diff = self.check()
        self.assertIn("-| lidar_bench | `BM_Simulator_Step` | 27500 ns |", diff)
        self.assertIn("+| lidar_bench | `BM_Simulator_Step` | 31000 ns |", diff)
        self.edit_json(self.bench, lambda d: d["figures"]["programs"][0]["benchmarks"][1].update(cpu_time=35.05))
        self.assertIn("+| particle_filter_bench | `BM_ParticleFilter_UpdateLidar` | 244 us | 250 us | "
                      "items_per_second 4.10 M | 144x", self.check())

    def test_a_failed_program_is_named(self):
        self.edit_json(self.bench, lambda d: d["figures"].update(failed_programs=["astar_bench"]))
        self.update()
        self.assertIn("3 benchmarks of 2 programs (", self.read_readme())
        self.assertIn("; **failed: astar_bench**", self.read_readme())

    def test_a_program_without_benchmarks_is_an_error_naming_file_and_program(self):
        self.edit_json(self.bench, lambda d: d["figures"]["programs"][1].pop("benchmarks"))
        self.assertError(self.check, self.bench, "figures do not fit the bench section",
                         'figures.programs[1] (lidar_bench) lacks a "benchmarks" list')
        self.edit_json(self.bench, lambda d: d["figures"].pop("programs"))
        self.assertError(self.check, self.bench, 'figures lacks a non-empty "programs" list')

    def test_a_benchmark_without_cpu_time_is_an_error_naming_file_and_benchmark(self):
        self.edit_json(self.bench, lambda d: d["figures"]["programs"][0]["benchmarks"][1].pop("cpu_time"))
        self.assertError(self.check, self.bench, "figures.programs[0] (particle_filter_bench).benchmarks[1] "
                         "(BM_ParticleFilter_UpdateLidarNaive) lacks cpu_time")
        self.edit_json(self.bench, lambda d: d["figures"]["programs"][0]["benchmarks"][0].update(time_unit="h"))
        self.assertError(self.check, self.bench, "benchmarks[0] (BM_ParticleFilter_UpdateLidar): time_unit 'h'")

    def test_newest_numbers_json_under_bench_results_is_taken(self):
        results = os.path.join(self.dir, "bench-results")
        figs = bench_figures()
        figs["programs"][1]["benchmarks"][0]["cpu_time"] = 19999.4
        self.write(os.path.join(results, "numbers.json"), "bench", figs,
                   dict(BENCH_PROV, commit="0000003", date_utc="2026-12-21T07:00:00Z"))
        self.write(os.path.join(self.runs, "r", "numbers.json"), "bench", bench_figures(),
                   dict(BENCH_PROV, commit="0000004", date_utc="2026-12-22T07:00:00Z"))
        self.update()
        with open(self.bench) as f:
            self.assertEqual(json.load(f)["provenance"]["commit"], "0000003", "bench taken from runs/")
        text = self.read_readme()
        self.assertIn("| lidar_bench | `BM_Simulator_Step` | 19999 ns |", text)
        self.assertIn("Measured at commit `0000003` on 2026-12-21 07:00 UTC", text)


class BenchNumbers(unittest.TestCase):
    """scripts/bench_numbers.py: Google Benchmark JSON files to a bench numbers.json."""

    SCRIPT = os.path.join(ROOT, "scripts", "bench_numbers.py")

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.prov = os.path.join(self.dir, "provenance.json")
        with open(self.prov, "w") as f:
            json.dump(BENCH_PROV, f)

    def tearDown(self):
        self.tmp.cleanup()

    def gbench(self, name, benchmarks):
        path = os.path.join(self.dir, name + ".json")
        with open(path, "w") as f:
            json.dump({"context": {"date": "2026-12-21T06:36:45+00:00", "num_cpus": 2, "mhz_per_cpu": 1996,
                                   "library_build_type": "debug", "host_name": "vm", "caches": []},
                       "benchmarks": benchmarks}, f)
        return path

    def run_script(self, *files, failed=()):
        out = os.path.join(self.dir, "numbers.json")
        p = subprocess.run(["/usr/bin/python3", self.SCRIPT, "--provenance", self.prov, "--out", out,
                            "--failed"] + list(failed) + ["--"] + list(files),
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        return p.returncode, p.stderr.decode(), out

    def test_every_benchmark_with_times_iterations_and_counters(self):
        a = self.gbench("astar_bench", [
            {"name": "BM_AStar_Planner_8room/min_time:2.000", "family_index": 0, "per_family_instance_index": 0,
             "run_name": "BM_AStar_Planner_8room/min_time:2.000", "run_type": "iteration", "repetitions": 1,
             "repetition_index": 0, "threads": 1, "iterations": 5, "real_time": 596.2, "cpu_time": 594.1,
             "time_unit": "ms", "expansions_per_s": 1.0564e7, "queries": 194}])
        b = self.gbench("lidar_bench", [
            {"name": "BM_Lidar_IndexedScan", "run_type": "iteration", "threads": 1, "iterations": 1000,
             "real_time": 32.5, "cpu_time": 32.1, "time_unit": "us", "items_per_second": 3.7e6, "label": "633 segs"},
            {"name": "BM_Broken", "iterations": 0, "real_time": 0, "cpu_time": 0, "time_unit": "ns",
             "error_occurred": True, "error_message": "differs"}])
        code, err, out = self.run_script(a, b, failed=["world_raster_bench"])
        self.assertEqual(code, 0, err)
        doc = readme_numbers.load_numbers(out, "bench")
        self.assertEqual(doc["provenance"], BENCH_PROV)
        f = doc["figures"]
        self.assertEqual(f["failed_programs"], ["world_raster_bench"])
        self.assertEqual([p["program"] for p in f["programs"]], ["astar_bench", "lidar_bench"])
        self.assertEqual(f["programs"][0]["benchmarks"], [
            {"name": "BM_AStar_Planner_8room/min_time:2.000", "real_time": 596.2, "cpu_time": 594.1,
             "time_unit": "ms", "iterations": 5, "counters": {"expansions_per_s": 1.0564e7, "queries": 194}}])
        self.assertEqual(f["programs"][0]["context"]["library_build_type"], "debug")
        self.assertNotIn("caches", f["programs"][0]["context"])
        idx, broken = f["programs"][1]["benchmarks"]
        self.assertEqual((idx["counters"], idx["label"]), ({"items_per_second": 3.7e6}, "633 segs"))
        self.assertEqual((broken["counters"], broken["error_message"]), ({}, "differs"))
        section = "\n".join(readme_numbers.render_section(doc, out))
        self.assertIn("| astar_bench | `BM_AStar_Planner_8room/min_time:2.000` | 594 ms | 596 ms | "
                      "expansions_per_s 10.6 M, queries 194 |  |", section)
        self.assertIn("| lidar_bench | `BM_Broken` | 0 ns | 0 ns | **error: differs**  |  |", section)
        self.assertIn("**failed: world_raster_bench**", section)

    def test_a_file_without_benchmarks_or_cpu_time_is_named(self):
        bad = os.path.join(self.dir, "bad_bench.json")
        with open(bad, "w") as f:
            json.dump({"context": {}}, f)
        code, err, out = self.run_script(bad)
        self.assertEqual(code, 2)
        self.assertIn("bench_numbers: error: %s: no \"benchmarks\" list" % bad, err)
        self.assertFalse(os.path.exists(out))
        a = self.gbench("lidar_bench", [{"name": "BM_X", "iterations": 1, "real_time": 1.0, "time_unit": "ns"}])
        code, err, _ = self.run_script(a)
        self.assertEqual(code, 2)
        self.assertIn("%s: benchmarks[0] (BM_X) lacks cpu_time" % a, err)


class RunSummary(unittest.TestCase):
    def test_a_run_that_never_reached_95_and_a_run_without_results(self):
        lines = summarize_run.summary_lines(dict(RUN_FIGURES, coverage=0.874,
                                                 time_to_coverage_s={"0.9": None, "0.95": None}))
        self.assertIn("coverage:         0.874 (95% not reached)", lines)
        demo = {k: RUN_FIGURES[k] for k in ("steps_recorded", "sim_first_s", "sim_last_s", "collisions",
                                             "path_length_m", "rejected_commands", "watchdog_resends",
                                             "watchdog_advances", "odometry_error_m")}
        lines = summarize_run.summary_lines(demo)
        self.assertEqual(len(lines), 5, lines)
        self.assertFalse([x for x in lines if x.startswith(("SLAM", "stop", "coverage", "beacons", "bag"))])

    def test_results_figures_take_what_the_summary_shows(self):
        results = {"world": "maze", "seed": 3, "stop_reason": "max_sim_time", "sim_time_s": 600.0,
                   "real_time_factor": 80.5, "coverage": 0.9, "time_to_coverage_s": {"0.9": 599},
                   "beacons": {"true": 9, "mapped": 8, "mse_m2": 0.01, "missed": 1, "spurious": 0},
                   "config": {"planner": "astar"}}
        f = summarize_run.results_figures(results)
        self.assertEqual(f["beacons"], {"true": 9, "mapped": 8, "spurious": 0})
        self.assertNotIn("config", f)
        lines = summarize_run.summary_lines(dict(RUN_FIGURES, **f))
        self.assertIn("stop reason:      max_sim_time after 600.0 s sim (80.5x real time)", lines)
        self.assertIn("beacons:          8 of 9 mapped, 0 spurious", lines)


class Sources(Fixture):
    def test_newest_numbers_json_of_each_kind_under_runs_is_taken_and_copied(self):
        older = dict(PROV, date_utc="2026-12-20T10:00:00Z", commit="0000001")
        newer = dict(PROV, date_utc="2026-12-21T06:00:00Z", commit="0000002")
        self.write(os.path.join(self.runs, "b", "numbers.json"), "run", RUN_FIGURES, older)
        self.write(os.path.join(self.runs, "a", "numbers.json"), "run", dict(RUN_FIGURES, collisions=7), newer)
        os.makedirs(os.path.join(self.runs, "eval-old"))
        with open(os.path.join(self.runs, "eval-old", "numbers.json"), "w") as f:
            json.dump({"mode": "quick", "numbers": []}, f)  # an evaluate file from before provenance
        os.makedirs(os.path.join(self.runs, "broken"))
        with open(os.path.join(self.runs, "broken", "numbers.json"), "w") as f:
            f.write("{not json")
        self.update()
        with open(os.path.join(self.numbers, "run.json")) as f:
            self.assertEqual(json.load(f)["provenance"]["commit"], "0000002")
        text = self.read_readme()
        self.assertIn("collisions:       7", text)
        self.assertIn("Measured at commit `0000002` on 2026-12-21 06:00 UTC", text)
        self.assertTrue(any("keeping" in m and "compare.json" in m for m in self.log), self.log)
        self.assertTrue(any("skipping" in m and "broken" in m for m in self.log), self.log)

    def test_a_numbers_json_under_runs_older_than_doc_numbers_is_not_taken(self):
        self.write(os.path.join(self.runs, "old", "numbers.json"), "run", dict(RUN_FIGURES, collisions=5),
                   dict(PROV, date_utc="2026-12-01T00:00:00Z"))
        self.update()
        self.assertNotIn("collisions:       5", self.read_readme())
        self.assertTrue(any("older than" in m and "run.json" in m for m in self.log), self.log)

    def test_from_takes_only_the_given_file(self):
        self.update()
        src = self.write(os.path.join(self.dir, "elsewhere", "numbers.json"), "compare", compare_figures(),
                         dict(PROV, commit="fedcba9"))
        self.write(os.path.join(self.runs, "r", "numbers.json"), "run", dict(RUN_FIGURES, collisions=9),
                   dict(PROV, date_utc="2027-01-01T00:00:00Z"))
        self.update([src])
        text = self.read_readme()
        self.assertIn("Measured at commit `fedcba9`", text)
        self.assertNotIn("collisions:       9", text, "--from also took the newest run under runs/")

    def test_from_a_kind_the_readme_does_not_mark_is_refused(self):
        src = self.write(os.path.join(self.dir, "s", "numbers.json"), "soak", SOAK_FIGURES)
        self.assertError(lambda: self.update([src]), src, "soak numbers.json", "has no numbers:soak section")

    def test_two_sources_of_one_kind_are_refused(self):
        a = self.write(os.path.join(self.dir, "a", "numbers.json"), "run", RUN_FIGURES)
        b = self.write(os.path.join(self.dir, "b", "numbers.json"), "run", RUN_FIGURES)
        self.assertError(lambda: self.update([a, b]), b, "a second run numbers.json")

    def test_a_marked_kind_without_any_numbers_is_an_error(self):
        os.remove(os.path.join(self.numbers, "run.json"))
        self.assertError(self.update, "numbers:run", "no run numbers.json under", "run.json")


class BadInput(Fixture):
    def readme_error(self, text, *fragments):
        self.write_readme(text)
        return self.assertError(self.check, self.readme, *fragments)

    def test_begin_without_end(self):
        self.readme_error("a\n<!-- numbers:run begin -->\nb\n", ":2:", "numbers:run begin without its end")

    def test_end_without_begin(self):
        self.readme_error("a\n<!-- numbers:run end -->\n", ":2:", "numbers:run end without its begin")

    def test_mismatched_end(self):
        self.readme_error("<!-- numbers:run begin -->\n<!-- numbers:compare end -->\n", ":2:",
                          "numbers:compare end without its begin")

    def test_nested_sections(self):
        self.readme_error("<!-- numbers:run begin -->\n<!-- numbers:compare begin -->\n", ":2:",
                          "numbers:compare begins inside numbers:run (begun at line 1)")

    def test_second_section_of_a_kind(self):
        self.readme_error(README + "<!-- numbers:run begin -->\n<!-- numbers:run end -->\n",
                          ":15:", "a second numbers:run section")

    def test_unknown_kind(self):
        self.readme_error("<!-- numbers:nope begin -->\n<!-- numbers:nope end -->\n", ":1:",
                          "unknown section kind 'nope'")

    def test_malformed_marker(self):
        self.readme_error("<!-- numbers:run begin\n", ":1:", "malformed marker")

    def json_error(self, content, *fragments):
        path = os.path.join(self.numbers, "run.json")
        with open(path, "w") as f:
            f.write(content if isinstance(content, str) else json.dumps(content))
        return self.assertError(self.check, path, *fragments)

    def good(self):
        return {"schema": 1, "kind": "run", "provenance": copy.deepcopy(PROV), "figures": dict(RUN_FIGURES)}

    def test_malformed_json(self):
        self.json_error('{"schema": 1, "kind": "run",', "not valid JSON", "line 1")

    def test_not_an_object(self):
        self.json_error([1, 2], "not a JSON object")

    def test_missing_file(self):
        os.remove(os.path.join(self.numbers, "run.json"))
        self.assertError(self.check, os.path.join(self.numbers, "run.json"), "no such file")

    def test_wrong_schema_and_kind(self):
        self.json_error(dict(self.good(), schema=2), "schema is 2, expected 1")
        self.json_error(dict(self.good(), kind="compare"), "kind is 'compare', expected 'run'")
        self.json_error(dict(self.good(), kind="nope"), "kind is 'nope', expected one of")

    def test_provenance_gaps(self):
        for keys in (("commit",), ("date_utc",), ("command",), ("machine", "nproc"), ("machine", "arch")):
            doc = self.good()
            d = doc["provenance"]
            for k in keys[:-1]:
                d = d[k]
            del d[keys[-1]]
            self.json_error(doc, "provenance lacks " + ".".join(keys))
        doc = self.good()
        doc["provenance"]["date_utc"] = "yesterday"
        self.json_error(doc, "provenance.date_utc 'yesterday' is not YYYY-mm-ddTHH:MM:SSZ")

    def test_figures_missing_or_not_fitting(self):
        doc = self.good()
        del doc["figures"]
        self.json_error(doc, "no figures")
        doc = self.good()
        del doc["figures"]["steps_recorded"]
        self.json_error(doc, "figures do not fit the run section", "KeyError", "steps_recorded")


class Cli(Fixture):
    def cli(self, *args):
        p = subprocess.run(["/usr/bin/python3", SCRIPT, "--readme", self.readme, "--numbers-dir", self.numbers,
                            "--runs-dir", self.runs] + list(args), stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE)
        return p.returncode, p.stdout.decode(), p.stderr.decode()

    def test_exit_codes(self):
        code, out, err = self.cli("--check")
        self.assertEqual(code, 1, out + err)
        self.assertIn("-stale text", out)
        self.assertIn("run `make readme-numbers`", err)
        code, out, err = self.cli()
        self.assertEqual(code, 0, out + err)
        self.assertIn("README.md: regenerated", out)
        self.assertEqual(self.cli("--check")[0], 0)
        with open(os.path.join(self.numbers, "compare.json"), "w") as f:
            f.write("[")
        code, out, err = self.cli("--check")
        self.assertEqual(code, 2)
        self.assertIn("readme_numbers: error: %s: not valid JSON" % os.path.join(self.numbers, "compare.json"),
                      err)
        code, _, err = self.cli("--check", "--from", self.readme)
        self.assertEqual(code, 2)
        self.assertIn("--check takes no --from", err)


def stand_in_run_all(runs, jobs=2, reuse=False, log=print, batch_dir=None):
    """ee_runs.run_all without roslaunch: each run "finishes" with results made from its args."""
    for i, run in enumerate(runs):
        seed = int(run.args.get("seed", 0))
        t = 60.0 + 10 * seed + (20 if run.args.get("goal_selector") == "frontier" else 0)
        run.returncode, run.wall_s = 0, 1.5
        run.results = {"stop_reason": "no_candidates", "sim_time_s": t + 5, "coverage": 1.0,
                       "time_to_coverage_s": {"0.95": t}, "path_length_to_coverage_m": {"0.95": t / 2},
                       "collisions": i % 2, "real_time_factor": 50.0, "path_length_m": t / 2 + 3,
                       "localization_error_m": {"mean": 0.3 if i == 0 else 0.05, "max": 0.6}}
    return runs


class SweepsWriteNumbers(unittest.TestCase):
    """compare_selectors.py and soak.py end to end with stand-in runs: numbers.json is written,
    loads as its kind, names the command, and renders what the command wrote and printed."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = os.path.join(self.tmp.name, "sweep")
        self.saved = (ee_runs.run_all, ee_runs.generate_world, sys.argv)
        ee_runs.run_all = stand_in_run_all

    def tearDown(self):
        ee_runs.run_all, ee_runs.generate_world, sys.argv = self.saved
        self.tmp.cleanup()

    def test_compare(self):
        sys.argv = [compare_selectors.__file__, "--worlds", "default", "--seeds", "1-2", "--selectors",
                    "entropy,frontier", "--out", self.out]
        with contextlib.redirect_stdout(io.StringIO()) as printed:
            self.assertEqual(compare_selectors.main(), 0)
        path = os.path.join(self.out, "numbers.json")
        doc = readme_numbers.load_numbers(path, "compare")
        self.assertEqual(doc["provenance"]["command"], "scripts/compare_selectors.py --worlds default "
                         "--seeds 1-2 --selectors entropy,frontier --out " + self.out)
        with open(os.path.join(self.out, "table.md")) as f:
            table = f.read()
        self.assertEqual(compare_selectors.render(doc["figures"]), table)
        self.assertIn(table, printed.getvalue())
        self.assertIn("| default | entropy | 2 | 2 | 75.0 ± 7.1 | 37.5 ± 3.5 | 0.79 (n=2) |", table)
        section = "\n".join(readme_numbers.render_section(doc, path))
        self.assertIn(table.rstrip("\n"), section)

    def test_soak(self):
        def world(seed, out_path, extra=()):
            os.makedirs(os.path.dirname(out_path), exist_ok=True)
            with open(out_path, "w") as f:
                f.write("start: [1.0, 2.0]\n")
            return out_path
        ee_runs.generate_world = world
        sys.argv = [soak.__file__]
        with contextlib.redirect_stdout(io.StringIO()) as printed:
            self.assertEqual(soak.main(["--n", "3", "--seed", "5", "--out", self.out]), 1)
        path = os.path.join(self.out, "numbers.json")
        doc = readme_numbers.load_numbers(path, "soak")
        self.assertEqual(doc["provenance"]["command"], "scripts/soak.py --n 3 --seed 5 --out " + self.out)
        f = doc["figures"]
        self.assertEqual((f["n"], f["seed"], f["counts"]["diverged"]), (3, 5, 1))
        # soak000 is recorded (every 5th run), and the stand-in run wrote no bag.
        self.assertEqual(f["counts"]["incomplete_bag"], 1)
        self.assertEqual([(x["kind"], x["run"]) for x in f["failures"]],
                         [("diverged", "soak000"), ("incomplete_bag", "soak000")])
        for line in soak.summary_lines(f):
            self.assertIn(line + "\n", printed.getvalue())


class Provenance(unittest.TestCase):
    def git(self, repo, *args):
        subprocess.run(["git", "-C", repo, "-c", "user.name=t", "-c", "user.email=t@t"] + list(args),
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def test_commit_with_dirty_mark(self):
        with tempfile.TemporaryDirectory() as repo:
            self.assertEqual(provenance.git_commit(repo), "unknown")
            self.git(repo, "init", "-q")
            with open(os.path.join(repo, "a.txt"), "w") as f:
                f.write("1\n")
            self.git(repo, "add", "a.txt")
            self.git(repo, "commit", "-q", "-m", "one")
            head = subprocess.run(["git", "-C", repo, "rev-parse", "--short", "HEAD"],
                                  stdout=subprocess.PIPE, check=True).stdout.decode().strip()
            self.assertEqual(provenance.git_commit(repo), head)
            with open(os.path.join(repo, "untracked.txt"), "w") as f:
                f.write("x\n")
            self.assertEqual(provenance.git_commit(repo), head, "an untracked file made the tree dirty")
            with open(os.path.join(repo, "a.txt"), "w") as f:
                f.write("2\n")
            self.assertEqual(provenance.git_commit(repo), head + "-dirty")

    def test_collect_and_write(self):
        p = provenance.collect("make run", root=ROOT, now=WHEN)
        self.assertEqual(p["date_utc"], "2026-12-21T05:40:12Z")
        self.assertEqual(p["machine"], {"nproc": len(os.sched_getaffinity(0)), "arch": os.uname().machine})
        self.assertEqual(p["command"], "make run")
        self.assertRegex(p["commit"], r"^[0-9a-f]{4,40}(-dirty)?$")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "numbers.json")
            provenance.write_numbers(path, "soak", p, SOAK_FIGURES)
            self.assertEqual(readme_numbers.load_numbers(path, "soak")["figures"], SOAK_FIGURES)
            with self.assertRaises(ValueError):
                provenance.write_numbers(path, "nope", p, {})

    def test_paths_under_the_checkout_become_relative(self):
        text = ("generate_world --out %s/runs/s/worlds/a.yaml && roslaunch x faults:=/elsewhere/f.yaml"
                % provenance.ROOT)
        self.assertEqual(provenance.checkout_relative(text),
                         "generate_world --out runs/s/worlds/a.yaml && roslaunch x faults:=/elsewhere/f.yaml")
        self.assertEqual(provenance.checkout_relative(text, "$PWD/"),
                         "generate_world --out $PWD/runs/s/worlds/a.yaml && roslaunch x faults:=/elsewhere/f.yaml")

    def test_command_line_quotes_and_shortens_the_script(self):
        line = provenance.command_line([os.path.join(ROOT, "scripts", "soak.py"), "--out", "a b"])
        self.assertEqual(line, "scripts/soak.py --out 'a b'")


if __name__ == "__main__":
    import rosunit
    # --gtest_output=xml:PATH (from CMakeLists.txt) names the result file.
    rosunit.unitrun("entropy_explorer", "readme_numbers", "__main__")
