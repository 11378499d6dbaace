#!/usr/bin/env python3
"""Where and when a measurement was made, and the numbers.json every measuring command writes.

A numbers.json (`make run`, `make compare`, `make evaluate`, `make soak`, `make bench`) is one JSON
object:

    {"schema": 1, "kind": "run" | "compare" | "evaluate" | "soak" | "bench",
     "provenance": {"commit": "45f89bb" or "45f89bb-dirty", "date_utc": "2026-12-21T05:40:12Z",
                    "machine": {"nproc": 2, "arch": "x86_64"}, "command": "..."},
     "figures": {...what the command measured...}}

`commit` is `git rev-parse --short HEAD` of the checkout the scripts live in, with "-dirty" when
a tracked file differs from HEAD (untracked files do not count, as with `git describe --dirty`),
"unknown" outside a git checkout. `nproc` is the number of cores this process may run on (what
`nproc` prints), `arch` what `uname -m` prints.

usage: provenance.py --command TEXT     print the provenance block as JSON (for scripts/run.sh)
"""
import argparse
import datetime
import json
import os
import platform
import shlex
import subprocess
import sys

# realpath: the workspace reaches scripts/ through a link, and git must run in the checkout.
ROOT = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
SCHEMA = 1
KINDS = ("run", "compare", "evaluate", "soak", "bench")


def _git(root, *args):
    return subprocess.run(["git", "-C", root] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.DEVNULL, timeout=30, check=True).stdout.decode()


def git_commit(root=ROOT):
    """Short HEAD of the checkout at `root`, "-dirty" appended when tracked files changed."""
    try:
        head = _git(root, "rev-parse", "--short", "HEAD").strip()
        changed = _git(root, "status", "--porcelain", "--untracked-files=no").strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if not head:
        return "unknown"
    return head + ("-dirty" if changed else "")


def command_line(argv):
    """argv as one shell-quoted line, a script path under the checkout relative to it."""
    argv = list(argv)
    if argv:
        path = os.path.realpath(argv[0])
        if path.startswith(ROOT + os.sep):
            argv[0] = os.path.relpath(path, ROOT)
    return " ".join(shlex.quote(a) for a in argv)


def checkout_relative(text, prefix="", root=ROOT):
    """`text` with every path under the checkout made relative to it (`prefix` before each, e.g.
    "$PWD/" for a command to run from the checkout): figures that do not depend on where the
    checkout was cloned (the README shows them)."""
    return text.replace(os.path.realpath(root) + os.sep, prefix)


def collect(command, root=ROOT, now=None):
    """The provenance block: commit, UTC date, machine, `command` (a string)."""
    now = now or datetime.datetime.now(datetime.timezone.utc)
    return {"commit": git_commit(root),
            "date_utc": now.astimezone(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "machine": {"nproc": len(os.sched_getaffinity(0)), "arch": platform.machine()},
            "command": command}


def write_numbers(path, kind, provenance, figures, extra=None):
    """Write a numbers.json; `extra` adds top-level keys (evaluate's older ones)."""
    if kind not in KINDS:
        raise ValueError("numbers.json kind must be one of %s, got %r" % (", ".join(KINDS), kind))
    doc = dict(extra or {})
    doc.update({"schema": SCHEMA, "kind": kind, "provenance": provenance, "figures": figures})
    with open(path, "w") as f:
        json.dump(doc, f, indent=1, sort_keys=True)
        f.write("\n")
    return doc


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--command", required=True, help="the command line to record")
    a = p.parse_args(argv)
    json.dump(collect(a.command), sys.stdout, indent=1, sort_keys=True)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
