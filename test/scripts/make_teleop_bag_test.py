#!/usr/bin/env python3
"""Unit tests of scripts/make_teleop_bag.py's key plans: a plan's presses (keys, holds, comments,
taps), every kind of bad line named as FILE:LINE with what is wrong, all bad lines at once, a
missing or empty plan, the shipped plans parse and fit their world's run, and a bad plan stops
the script (exit 2) before anything is started. No ROS master, no tmux."""
import contextlib
import glob
import io
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import make_teleop_bag as m  # noqa: E402


def errors_of(text, name="p.txt"):
    """The PlanError message parse_plan gives for `text` (fails when it accepts it)."""
    try:
        m.parse_plan(text, name)
    except m.PlanError as e:
        return str(e)
    raise AssertionError("parse_plan accepted a bad plan: %r" % text)


class ParsePlan(unittest.TestCase):
    def test_presses_in_order_with_comments_and_blank_lines(self):
        plan = m.parse_plan("# header\n\n+ 0\nd 2.5   # east\n  wait 1\nup 0.3\nspace 0\n", "p.txt")
        self.assertEqual([(p.key, p.hold_s, p.line) for p in plan],
                         [("+", 0.0, 3), ("d", 2.5, 4), (None, 1.0, 5), ("up", 0.3, 6), ("space", 0.0, 7)])
        self.assertAlmostEqual(m.duration_s(plan), 3.8)

    def test_every_key_has_its_tmux_keys(self):
        for key in "wasdqezcx+-":
            self.assertEqual(m.KEYS[key], ["-l", key])
        self.assertEqual(m.KEYS["up"], ["Up"])
        self.assertEqual(m.KEYS["space"], ["-l", " "])

    def test_unknown_key_is_named_with_file_and_line(self):
        text = errors_of("d 1\np 2\n")
        self.assertIn("p.txt:2: unknown key 'p'", text)
        self.assertIn("wait", text)  # the message lists the keys

    def test_bad_hold(self):
        self.assertIn("p.txt:1: HOLD_S must be a number of seconds, got 'long'", errors_of("d long\n"))
        self.assertIn("p.txt:1: HOLD_S must be finite and >= 0, got '-1'", errors_of("d -1\n"))
        self.assertIn("p.txt:1: HOLD_S must be finite and >= 0, got 'inf'", errors_of("d inf\n"))
        self.assertIn("p.txt:1: HOLD_S must be finite and >= 0, got 'nan'", errors_of("d nan\n"))

    def test_wrong_field_count(self):
        self.assertIn("p.txt:1: expected 'KEY HOLD_S', got 'd'", errors_of("d\n"))
        self.assertIn("p.txt:1: expected 'KEY HOLD_S', got 'd 1 2'", errors_of("d 1 2\n"))

    def test_wait_zero_is_refused(self):
        self.assertIn("p.txt:1: 'wait 0' waits for nothing", errors_of("wait 0\n"))

    def test_every_bad_line_is_listed(self):
        text = errors_of("d 1\nk 1\ns x\nwait 0\n")
        for line in ("p.txt:2:", "p.txt:3:", "p.txt:4:"):
            self.assertIn(line, text)
        self.assertNotIn("p.txt:1:", text)

    def test_a_plan_without_presses(self):
        self.assertIn("p.txt: no key presses", errors_of("# nothing\n\n"))

    def test_missing_file_is_named(self):
        with self.assertRaises(m.PlanError) as e:
            m.load_plan("/nonexistent/plan.txt")
        self.assertIn("cannot read the teleop plan /nonexistent/plan.txt", str(e.exception))


class ShippedPlans(unittest.TestCase):
    def test_shipped_plans_parse(self):
        paths = glob.glob(os.path.join(ROOT, "config", "teleop", "*_plan.txt"))
        paths.append(os.path.join(ROOT, "test", "data", "teleop_short_plan.txt"))
        self.assertIn("default_plan.txt", {os.path.basename(p) for p in paths})
        for path in paths:
            plan = m.load_plan(path)
            self.assertGreater(m.duration_s(plan), 10.0, path)
            self.assertTrue(any(p.key in "wasdqezc" for p in plan if p.key), path)

    def test_each_world_plan_names_a_world(self):
        for path in glob.glob(os.path.join(ROOT, "config", "teleop", "*_plan.txt")):
            world = os.path.basename(path)[:-len("_plan.txt")]
            self.assertTrue(os.path.exists(os.path.join(ROOT, "config", "worlds", world + ".yaml")), path)


class Main(unittest.TestCase):
    def test_a_bad_plan_stops_before_anything_starts(self):
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            f.write("+ 0\nd 1\njump 2\n")
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            code = m.main(["--plan", f.name, "--out", os.path.join(tempfile.mkdtemp(), "run")])
        os.remove(f.name)
        self.assertEqual(code, 2)
        self.assertIn("%s:3: unknown key 'jump'" % f.name, err.getvalue())

    def test_default_plan_follows_the_world(self):
        a = m.parse_args(["--world", "/some/where/maze.yaml"])
        self.assertTrue(a.plan.endswith(os.path.join("config", "teleop", "maze_plan.txt")))

    def test_bad_repeat_is_refused(self):
        err = io.StringIO()
        with contextlib.redirect_stderr(err), self.assertRaises(SystemExit) as e:
            m.parse_args(["--repeat-s", "0"])
        self.assertEqual(e.exception.code, 2)
        self.assertIn("--repeat-s must be finite and > 0", err.getvalue())
        err = io.StringIO()
        with contextlib.redirect_stderr(err), self.assertRaises(SystemExit):
            m.parse_args(["--repeat-s", "0.7"])
        self.assertIn("--repeat-s must be below the teleop's key timeout (0.6 s)", err.getvalue())

    def test_tmux_commands_type_the_keys(self):
        self.assertEqual(m.send_keys_command("w"), "send-keys -t teleop -l -- 'w'")
        self.assertEqual(m.send_keys_command("-"), "send-keys -t teleop -l -- '-'")
        self.assertEqual(m.send_keys_command("space"), "send-keys -t teleop -l -- ' '")
        self.assertEqual(m.send_keys_command("left"), "send-keys -t teleop Left")


if __name__ == "__main__":
    import rosunit
    # --gtest_output=xml:PATH (from CMakeLists.txt) names the result file, --text prints to
    # the terminal instead.
    rosunit.unitrun("entropy_explorer", "make_teleop_bag", "__main__")
