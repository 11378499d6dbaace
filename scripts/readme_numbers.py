#!/usr/bin/env python3
"""`make readme-numbers [FROM="a/numbers.json b/numbers.json"]`: regenerate README.md's measured
sections from numbers.json files, so that every figure in them was measured, at a stated commit.

A section is the lines between `<!-- numbers:KIND begin -->` and `<!-- numbers:KIND end -->`,
KIND one of run, compare, evaluate, soak, bench, each at most once. Its text is generated from
doc/numbers/KIND.json (committed, since runs/ is not): a line naming the commit, date, machine
and command the numbers were measured with, then the command's own summary or table (bench: one
table of every benchmark, from `make bench`'s bench-results/numbers.json). Without --from, each
marked kind takes the newest numbers.json of that kind under runs/ (bench: under bench-results/;
by its provenance date) and copies it to doc/numbers/KIND.json; a kind with none under runs/ keeps its
doc/numbers file, and so does one whose doc/numbers file is newer. With --from, only the given
files are copied. Then README.md is regenerated
from doc/numbers/. --check regenerates in memory and exits 1 when a section differs.

usage: readme_numbers.py [--from FILE ...] [--check] [--readme README.md]
                         [--numbers-dir doc/numbers] [--runs-dir runs] [--bench-dir bench-results]
Exit status: 0 done (or up to date), 1 --check found a difference, 2 bad input (the message
names the file and what is wrong)."""
import argparse
import datetime
import difflib
import json
import math
import os
import re
import shutil
import sys

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
import compare_selectors  # noqa: E402
import provenance  # noqa: E402
import soak  # noqa: E402
import summarize_run  # noqa: E402

ROOT = os.path.dirname(HERE)
MARKER = re.compile(r"^<!-- numbers:(\S+) (begin|end) -->\s*$")
PROVENANCE_KEYS = (("commit",), ("date_utc",), ("machine", "nproc"), ("machine", "arch"), ("command",))


class NumbersError(Exception):
    """Bad input: a README's markers, a numbers.json; the message names the file."""


def rel(path):
    path = os.path.realpath(path)
    return os.path.relpath(path, ROOT) if path.startswith(ROOT + os.sep) else path


def parse_sections(text, path):
    """{kind: (begin, end)} line indices of the markers in `text` (the README at `path`)."""
    sections, open_kind, begin = {}, None, None
    for i, line in enumerate(text.split("\n")):
        m = MARKER.match(line)
        if not m:
            if line.lstrip().startswith("<!-- numbers:"):  # a mention inside a line is text
                raise NumbersError("%s:%d: malformed marker %r (expected `<!-- numbers:KIND begin -->` "
                                   "or `... end -->` alone on its line)" % (rel(path), i + 1, line.strip()))
            continue
        kind, edge = m.groups()
        where = "%s:%d" % (rel(path), i + 1)
        if kind not in provenance.KINDS:
            raise NumbersError("%s: unknown section kind %r (known: %s)" % (where, kind,
                                                                           ", ".join(provenance.KINDS)))
        if edge == "begin":
            if open_kind is not None:
                raise NumbersError("%s: numbers:%s begins inside numbers:%s (begun at line %d)"
                                   % (where, kind, open_kind, begin + 1))
            if kind in sections:
                raise NumbersError("%s: a second numbers:%s section" % (where, kind))
            open_kind, begin = kind, i
        else:
            if open_kind != kind:
                raise NumbersError("%s: numbers:%s end without its begin" % (where, kind))
            sections[kind] = (begin, i)
            open_kind = None
    if open_kind is not None:
        raise NumbersError("%s:%d: numbers:%s begin without its end marker"
                           % (rel(path), begin + 1, open_kind))
    return sections


def load_numbers(path, kind=None):
    """A numbers.json as a dict, checked for what the README needs; `kind` when it must be one."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise NumbersError("%s: no such file" % rel(path))
    except ValueError as e:
        raise NumbersError("%s: not valid JSON: %s" % (rel(path), e))
    except OSError as e:
        raise NumbersError("%s: unreadable: %s" % (rel(path), e))
    if not isinstance(doc, dict):
        raise NumbersError("%s: not a JSON object" % rel(path))
    if doc.get("schema") != provenance.SCHEMA:
        raise NumbersError("%s: schema is %r, expected %d" % (rel(path), doc.get("schema"), provenance.SCHEMA))
    if doc.get("kind") not in provenance.KINDS:
        raise NumbersError("%s: kind is %r, expected one of %s" % (rel(path), doc.get("kind"),
                                                                 ", ".join(provenance.KINDS)))
    if kind is not None and doc["kind"] != kind:
        raise NumbersError("%s: kind is %r, expected %r" % (rel(path), doc["kind"], kind))
    for keys in PROVENANCE_KEYS:
        value = doc.get("provenance")
        for k in keys:
            value = value.get(k) if isinstance(value, dict) else None
        if value is None:
            raise NumbersError("%s: provenance lacks %s" % (rel(path), ".".join(keys)))
    try:
        datetime.datetime.strptime(doc["provenance"]["date_utc"], "%Y-%m-%dT%H:%M:%SZ")
    except (TypeError, ValueError):
        raise NumbersError("%s: provenance.date_utc %r is not YYYY-mm-ddTHH:MM:SSZ"
                           % (rel(path), doc["provenance"]["date_utc"]))
    figures_key = "numbers" if doc["kind"] == "evaluate" else "figures"
    if not isinstance(doc.get(figures_key), (dict, list)):
        raise NumbersError("%s: no %s" % (rel(path), figures_key))
    return doc


def render_run(doc):
    return ["```", "==== summary ===="] + summarize_run.summary_lines(doc["figures"]) + ["```"]


def render_compare(doc):
    return compare_selectors.render(doc["figures"]).rstrip("\n").split("\n")


def render_soak(doc):
    return ["```"] + soak.summary_lines(doc["figures"]) + ["```"]


def runs_label(names):
    """A row label for aggregated runs named <prefix>_s<seed>: the prefix and the count."""
    if len(names) == 1:
        return names[0]
    prefix = re.sub(r"_s?$", "", os.path.commonprefix(list(names)))
    return "%s (%d runs)" % (prefix or "runs", len(names))


def render_evaluate(doc):
    """Every aggregated figure of the evaluation (mean ± 95 % CI over runs): one table per report
    table, a row per group of runs, a column per results-JSON key."""
    tables = {}
    for n in doc["numbers"]:
        if n.get("agg") != "mean_ci95":
            continue
        t = tables.setdefault(n["table"], {"keys": [], "rows": {}})
        if n["key"] not in t["keys"]:
            t["keys"].append(n["key"])
        t["rows"].setdefault(runs_label(n["runs"]), {})[n["key"]] = n["text"]
    if not tables:
        raise ValueError("no mean_ci95 entries in numbers")
    lines = ["%s mode, %d runs (%d failed), %.0f s wall. Mean ± 95 %% CI (Student t) over the runs "
             "of each row, from their results JSON:" % (doc["mode"], len(doc["runs"]),
                                                        len(doc["failed_runs"]), doc["wall_time_s"])]
    for name, t in tables.items():
        lines += ["", "| %s | %s |" % (name, " | ".join("`%s`" % k for k in t["keys"])),
                  "|---|" + "---|" * len(t["keys"])]
        for label, cells in t["rows"].items():
            lines.append("| %s | %s |" % (label, " | ".join(cells.get(k, "") for k in t["keys"])))
    return lines


# The ratio column of the bench table: benchmark -> its baseline in the same program (the slower
# reference implementation it is measured against); the cell is baseline CPU time / this CPU time.
BENCH_BASELINES = {
    "BM_AStar_Planner_8room/min_time:2.000": "BM_AStar_Reference_8room/min_time:2.000",
    "BM_AStar_Planner_Random512/min_time:2.000": "BM_AStar_Reference_Random512/min_time:2.000",
    "BM_PlanningGrid_PathLengths/0": "BM_PlanningGrid_PathLengths_TextbookBaseline/0",
    "BM_PlanningGrid_PathLengths/1": "BM_PlanningGrid_PathLengths_TextbookBaseline/1",
    "BM_PlanningGridFromMap": "BM_PlanningGridFromMap_DistanceTransformBaseline",
    "BM_Lidar_IndexedScan": "BM_Lidar_BruteForceScan",
    "BM_OccupancyGrid_IntegrateScan": "BM_OctoMap_InsertPointCloud",
    "BM_Session_GridOnly": "BM_Session_OctoMapInsertPointCloud",
    "BM_Session_GridPlusMirror": "BM_Session_OctoMapInsertPointCloud",
    "BM_ParticleFilter_Update": "BM_ParticleFilter_UpdateNaiveAoS",
    "BM_ParticleFilter_UpdateLidar": "BM_ParticleFilter_UpdateLidarNaive",
    "BM_LikelihoodField_Update/incremental:1": "BM_LikelihoodField_Update/incremental:0",
    "BM_ProposePoses/expected_beacons:1": "BM_ProposePoses/expected_beacons:0",
}
BENCH_FIELDS = ("name", "cpu_time", "real_time", "time_unit", "iterations")
TIME_UNITS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def significant(value, digits=3):
    """`value` with about `digits` significant figures and no exponent: 0.0123, 1.23, 123, 12345."""
    if value == 0 or not math.isfinite(value):
        return "%g" % value
    decimals = max(0, digits - 1 - int(math.floor(math.log10(abs(value)))))
    return "%.*f" % (decimals, value)


def si(value):
    """A counter with an SI prefix: 23400000 -> 23.4 M; a whole number under 1000 as one (30.0 -> 30)."""
    if abs(value) < 1000 and float(value).is_integer():
        return "%d" % value
    for factor, prefix in ((1e12, " T"), (1e9, " G"), (1e6, " M"), (1e3, " k")):
        if abs(value) >= factor:
            return significant(value / factor) + prefix
    return significant(value)


def bench_programs(doc):
    """figures.programs of a bench numbers.json, checked: ValueError names what is missing where."""
    programs = doc["figures"].get("programs") if isinstance(doc["figures"], dict) else None
    if not isinstance(programs, list) or not programs:
        raise ValueError('figures lacks a non-empty "programs" list')
    for i, prog in enumerate(programs):
        where = "figures.programs[%d]" % i
        if not isinstance(prog, dict) or not isinstance(prog.get("program"), str):
            raise ValueError('%s lacks "program" (its name)' % where)
        where += " (%s)" % prog["program"]
        if not isinstance(prog.get("benchmarks"), list):
            raise ValueError('%s lacks a "benchmarks" list' % where)
        for j, b in enumerate(prog["benchmarks"]):
            name = b.get("name") if isinstance(b, dict) else None
            missing = [k for k in BENCH_FIELDS if not isinstance(b, dict) or k not in b]
            if missing:
                raise ValueError("%s.benchmarks[%d] (%s) lacks %s" % (where, j, name or "unnamed",
                                                                      ", ".join(missing)))
            if b["time_unit"] not in TIME_UNITS:
                raise ValueError("%s.benchmarks[%d] (%s): time_unit %r is not one of %s"
                                 % (where, j, name, b["time_unit"], ", ".join(TIME_UNITS)))
    return programs


def render_bench(doc):
    """One table of every benchmark of every program: CPU and real time per iteration, the user
    counters, and CPU-time ratios to the baselines named in BENCH_BASELINES."""
    programs = bench_programs(doc)
    failed = doc["figures"].get("failed_programs") or []
    lines = ["%d benchmarks of %d programs (`bench/*_bench.cpp`, one Google Benchmark run each; time per "
             "iteration; on a shared machine CPU time is the fairer column)%s. The last column is this "
             "benchmark's speed against the baseline it names, in the same program (baseline CPU time / "
             "this CPU time)." % (sum(len(p["benchmarks"]) for p in programs), len(programs),
                                  "; **failed: %s**" % ", ".join(failed) if failed else ""),
             "", "| program | benchmark | CPU time | real time | counters | vs baseline |",
             "|---|---|---|---|---|---|"]
    for prog in programs:
        cpu_s = {b["name"]: b["cpu_time"] * TIME_UNITS[b["time_unit"]] for b in prog["benchmarks"]}
        for b in prog["benchmarks"]:
            unit = b["time_unit"]
            counters = ", ".join("%s %s" % (k, si(v)) for k, v in sorted((b.get("counters") or {}).items()))
            if b.get("error_message"):
                counters = ("**error: %s** " % b["error_message"]) + counters
            base = BENCH_BASELINES.get(b["name"])
            ratio = ""
            if base in cpu_s and cpu_s[b["name"]] > 0:
                ratio = "%sx `%s`" % (significant(cpu_s[base] / cpu_s[b["name"]]), base)
            counters = counters.replace("|", "\\|")
            lines.append("| %s | `%s` | %s %s | %s %s | %s | %s |"
                         % (prog["program"], b["name"], significant(b["cpu_time"]), unit,
                            significant(b["real_time"]), unit, counters, ratio))
    return lines


RENDERERS = {"run": render_run, "compare": render_compare, "evaluate": render_evaluate, "soak": render_soak,
             "bench": render_bench}


def render_section(doc, path):
    """The lines of a section (without its markers) generated from numbers.json `doc` at `path`."""
    p = doc["provenance"]
    date = datetime.datetime.strptime(p["date_utc"], "%Y-%m-%dT%H:%M:%SZ").strftime("%Y-%m-%d %H:%M UTC")
    head = ("Measured at commit `%s` on %s (%d cores, %s) with `%s`; generated by `make readme-numbers` "
            "from `%s`." % (p["commit"], date, p["machine"]["nproc"], p["machine"]["arch"], p["command"],
                            rel(path)))
    try:
        body = RENDERERS[doc["kind"]](doc)
    except (KeyError, TypeError, ValueError, IndexError) as e:
        raise NumbersError("%s: figures do not fit the %s section (%s: %s)"
                           % (rel(path), doc["kind"], type(e).__name__, e))
    return [head, ""] + body + [""]


def generate(readme_text, readme_path, numbers_dir):
    """readme_text with every marked section regenerated from numbers_dir/KIND.json."""
    lines = readme_text.split("\n")
    sections = parse_sections(readme_text, readme_path)
    for kind, (begin, end) in sorted(sections.items(), key=lambda kv: -kv[1][0]):
        path = os.path.join(numbers_dir, kind + ".json")
        lines[begin + 1:end] = render_section(load_numbers(path, kind), path)
    return "\n".join(lines)


def check(readme_path, numbers_dir):
    """The unified diff of README.md against what numbers_dir generates ("" when they agree)."""
    with open(readme_path) as f:
        text = f.read()
    new = generate(text, readme_path, numbers_dir)
    return "".join(difflib.unified_diff(text.splitlines(True), new.splitlines(True),
                                        rel(readme_path), "generated from " + rel(numbers_dir)))


def newest(runs_dir, kind, warn):
    """The newest numbers.json of `kind` under runs_dir (by provenance date), or None."""
    best = None
    for d, _, files in os.walk(runs_dir):
        if "numbers.json" not in files:
            continue
        path = os.path.join(d, "numbers.json")
        try:
            with open(path) as f:
                doc = json.load(f)
        except (OSError, ValueError) as e:
            warn("skipping %s: %s" % (rel(path), e))
            continue
        if not isinstance(doc, dict) or doc.get("kind") != kind or not isinstance(doc.get("provenance"), dict):
            continue  # an older evaluate numbers.json has no kind: not a source
        key = (str(doc["provenance"].get("date_utc")), os.path.getmtime(path))
        if best is None or key > best[0]:
            best = (key, path)
    return best and best[1]


def source_dir(kind, runs_dir, bench_dir):
    """Where the numbers.json files of `kind` are looked for: bench_dir for bench, else runs_dir."""
    return bench_dir if kind == "bench" else runs_dir


def update(readme_path, numbers_dir, runs_dir, sources, log=print, bench_dir=None):
    """Copy the chosen numbers.json files into numbers_dir, regenerate README.md; True if changed.
    bench's numbers.json is looked for under bench_dir (default: bench-results/ beside runs_dir)."""
    if bench_dir is None:
        bench_dir = os.path.join(os.path.dirname(os.path.abspath(runs_dir)), "bench-results")
    with open(readme_path) as f:
        text = f.read()
    kinds = parse_sections(text, readme_path)
    chosen = {}
    for src in sources:
        doc = load_numbers(src)
        if doc["kind"] not in kinds:
            raise NumbersError("%s: a %s numbers.json, but %s has no numbers:%s section"
                               % (rel(src), doc["kind"], rel(readme_path), doc["kind"]))
        if doc["kind"] in chosen:
            raise NumbersError("%s: a second %s numbers.json (after %s)" % (rel(src), doc["kind"],
                                                                          rel(chosen[doc["kind"]])))
        chosen[doc["kind"]] = src
    if not sources:
        for kind in kinds:
            where = source_dir(kind, runs_dir, bench_dir)
            src = newest(where, kind, log) if os.path.isdir(where) else None
            kept = os.path.join(numbers_dir, kind + ".json")
            if src:
                date = load_numbers(src, kind)["provenance"]["date_utc"]
                if os.path.exists(kept) and load_numbers(kept, kind)["provenance"]["date_utc"] > date:
                    log("numbers:%s: %s is older than %s, keeping it" % (kind, rel(src), rel(kept)))
                else:
                    chosen[kind] = src
            elif not os.path.exists(kept):
                raise NumbersError("numbers:%s: no %s numbers.json under %s and no %s"
                                   % (kind, kind, rel(where), rel(kept)))
            else:
                log("numbers:%s: none under %s, keeping %s" % (kind, rel(where), rel(kept)))
    os.makedirs(numbers_dir, exist_ok=True)
    for kind, src in sorted(chosen.items()):
        dst = os.path.join(numbers_dir, kind + ".json")
        if os.path.abspath(src) != os.path.abspath(dst):
            shutil.copyfile(src, dst)
        log("numbers:%s: %s -> %s" % (kind, rel(src), rel(dst)))
    new = generate(text, readme_path, numbers_dir)
    if new != text:
        with open(readme_path, "w") as f:
            f.write(new)
    log("%s: %s" % (rel(readme_path), "regenerated" if new != text else "up to date"))
    return new != text


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--from", dest="sources", nargs="+", default=[], metavar="FILE",
                   help="numbers.json files to take (default: the newest of each kind under --runs-dir)")
    p.add_argument("--check", action="store_true",
                   help="exit 1 when a section differs from what --numbers-dir generates; change nothing")
    p.add_argument("--readme", default=os.path.join(ROOT, "README.md"))
    p.add_argument("--numbers-dir", default=os.path.join(ROOT, "doc", "numbers"))
    p.add_argument("--runs-dir", default=os.path.join(ROOT, "runs"))
    p.add_argument("--bench-dir", default=os.path.join(ROOT, "bench-results"),
                   help="where make bench writes numbers.json (the bench kind's source)")
    a = p.parse_args(argv)
    if a.check and a.sources:
        p.error("--check takes no --from: it compares with --numbers-dir")
    try:
        if a.check:
            diff = check(a.readme, a.numbers_dir)
            if diff:
                sys.stdout.write(diff)
                print("readme_numbers: %s differs from what %s generates; run `make readme-numbers`"
                      % (rel(a.readme), rel(a.numbers_dir)), file=sys.stderr)
                return 1
            return 0
        update(a.readme, a.numbers_dir, a.runs_dir, a.sources,
               log=lambda m: print("readme_numbers: " + m), bench_dir=a.bench_dir)
    except NumbersError as e:
        print("readme_numbers: error: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
