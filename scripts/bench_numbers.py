#!/usr/bin/env python3
"""`make bench`'s numbers.json: the Google Benchmark JSON files (--benchmark_out) of one `make bench`
run gathered into one numbers.json of kind "bench" with the provenance taken when it started.

figures: {"programs": [{"program": NAME, "context": {...}, "benchmarks": [{"name", "real_time",
"cpu_time", "time_unit", "iterations", "counters": {...}}, ...]}, ...], "failed_programs": [...]}.
"counters" holds every user counter Google Benchmark wrote next to the standard fields
(items_per_second, bytes_per_second, the programs' own counters); "label" and "error_message"
are kept when present. A program is named after its file (astar_bench.json -> astar_bench).

usage: bench_numbers.py --provenance PROV.json --out numbers.json [--failed NAME ...] BENCH.json ...
Exit status: 0 written, 2 bad input (the message names the file and what is missing)."""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
import provenance  # noqa: E402

# The fields of a Google Benchmark run that are not user counters (benchmark 1.7's JSON reporter).
STANDARD = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations",
            "real_time", "cpu_time", "time_unit", "family_index", "per_family_instance_index",
            "aggregate_name", "aggregate_unit", "label", "error_occurred", "error_message", "big_o",
            "rms", "complexity"}
REQUIRED = ("name", "real_time", "cpu_time", "time_unit", "iterations")
CONTEXT_KEYS = ("date", "num_cpus", "mhz_per_cpu", "cpu_scaling_enabled", "load_avg", "library_build_type")


class BenchError(Exception):
    """A Google Benchmark JSON file without what numbers.json needs; the message names it."""


def program_figures(path):
    """One program's entry of figures["programs"] from its --benchmark_out JSON at `path`."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise BenchError("%s: no such file" % path)
    except ValueError as e:
        raise BenchError("%s: not valid JSON: %s" % (path, e))
    if not isinstance(doc, dict) or not isinstance(doc.get("benchmarks"), list):
        raise BenchError("%s: no \"benchmarks\" list (not a Google Benchmark JSON file?)" % path)
    benchmarks = []
    for i, b in enumerate(doc["benchmarks"]):
        if not isinstance(b, dict):
            raise BenchError("%s: benchmarks[%d] is not an object" % (path, i))
        missing = [k for k in REQUIRED if k not in b]
        if missing:
            raise BenchError("%s: benchmarks[%d] (%s) lacks %s" % (path, i, b.get("name", "unnamed"),
                                                                    ", ".join(missing)))
        entry = {k: b[k] for k in REQUIRED}
        entry["counters"] = {k: v for k, v in b.items()
                             if k not in STANDARD and isinstance(v, (int, float)) and not isinstance(v, bool)}
        for k in ("label", "error_message"):
            if b.get(k):
                entry[k] = b[k]
        benchmarks.append(entry)
    context = doc.get("context") if isinstance(doc.get("context"), dict) else {}
    return {"program": os.path.splitext(os.path.basename(path))[0],
            "context": {k: context[k] for k in CONTEXT_KEYS if k in context},
            "benchmarks": benchmarks}


def figures(paths, failed=()):
    return {"programs": [program_figures(p) for p in paths], "failed_programs": list(failed)}


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--provenance", required=True, help="provenance block (provenance.py --command) "
                   "written when make bench started")
    p.add_argument("--out", required=True)
    p.add_argument("--failed", nargs="*", default=[], metavar="NAME", help="programs that exited non-zero")
    p.add_argument("files", nargs="*", help="--benchmark_out JSON files of the programs that ran")
    a = p.parse_args(argv)
    try:
        try:
            with open(a.provenance) as f:
                prov = json.load(f)
        except (OSError, ValueError) as e:
            raise BenchError("%s: %s" % (a.provenance, e))
        figs = figures(a.files, a.failed)
    except BenchError as e:
        print("bench_numbers: error: %s" % e, file=sys.stderr)
        return 2
    provenance.write_numbers(a.out, "bench", prov, figs)
    print("bench_numbers: %d programs, %d benchmarks -> %s"
          % (len(figs["programs"]), sum(len(x["benchmarks"]) for x in figs["programs"]), a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
