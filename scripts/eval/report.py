"""report.md assembly. Every number taken from a results JSON goes through json_cell(), which
records (table, run, key path, text) in numbers.json so the evaluation test can check each one
against the run's results JSON."""
import csv
import json
import os

from . import stats


class Report:
    def __init__(self, out_dir):
        self.out_dir = out_dir
        self.lines = []
        self.numbers = []  # {"table", "run", "key", "text"}
        self.files = []    # every PNG / CSV written, relative to out_dir

    def h(self, level, text):
        self.lines += ["", "#" * level + " " + text, ""]

    def p(self, text):
        self.lines += [text, ""]

    def image(self, name, caption):
        self.files.append(name)
        self.lines += ["![%s](%s)" % (caption, name), ""]

    def json_cell(self, table, run, key):
        """The formatted value of `key` (stats.get_path syntax) in `run`'s results JSON."""
        text = stats.fmt(stats.get_path(run.results, key) if run.results else None)
        self.numbers.append({"table": table, "run": run.name, "key": key, "text": text})
        return text

    def agg_cell(self, table, runs, key):
        """Mean ± 95 % CI over `runs` of `key` in their results JSON (missing values skipped)."""
        values = [stats.get_path(r.results, key) if r.results else None for r in runs]
        text = stats.fmt_ci(stats.mean(values), stats.ci95(values))
        self.numbers.append({"table": table, "runs": [r.name for r in runs], "key": key,
                             "agg": "mean_ci95", "text": text})
        return text

    def table(self, name, header, rows):
        """A markdown table; `name` is written above it as an HTML comment for the test."""
        self.lines.append("<!-- table: %s -->" % name)
        self.lines.append("| " + " | ".join(header) + " |")
        self.lines.append("|" + "---|" * len(header))
        for row in rows:
            self.lines.append("| " + " | ".join(str(c) for c in row) + " |")
        self.lines.append("")

    def csv(self, name, header, rows):
        path = os.path.join(self.out_dir, name)
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            for row in rows:
                w.writerow(["" if v is None else (repr(v) if isinstance(v, float) else v) for v in row])
        self.files.append(name)

    def write(self, extra):
        with open(os.path.join(self.out_dir, "report.md"), "w") as f:
            f.write("\n".join(self.lines).lstrip("\n") + "\n")
        with open(os.path.join(self.out_dir, "numbers.json"), "w") as f:
            json.dump(dict(extra, numbers=self.numbers, files=self.files), f, indent=1, sort_keys=True)
