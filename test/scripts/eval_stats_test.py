#!/usr/bin/env python3
"""Unit tests of scripts/eval/stats.py: known answers for every statistic and format, the
values it must skip (None, NaN, +-Inf), the empty and one-value cases, and the path syntax of
get_path. No ROS master: rosunit only writes the xunit result for catkin's run_tests."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from eval import stats  # noqa: E402

NAN = float("nan")
INF = float("inf")


class Finite(unittest.TestCase):
    def test_drops_missing_and_non_finite_values(self):
        self.assertEqual(stats.finite([1, None, 2.5, NAN, INF, -INF, -3]), [1.0, 2.5, -3.0])

    def test_returns_floats(self):
        self.assertTrue(all(isinstance(v, float) for v in stats.finite([1, 2, True])))

    def test_empty(self):
        self.assertEqual(stats.finite([]), [])


class MeanStdMedian(unittest.TestCase):
    def test_mean_known_answer_ignores_missing(self):
        self.assertAlmostEqual(stats.mean([1, 2, 3, None, NAN, INF]), 2.0)

    def test_mean_none_without_values(self):
        self.assertIsNone(stats.mean([]))
        self.assertIsNone(stats.mean([None, NAN]))

    def test_std_is_the_sample_std(self):
        # Mean 5, squared deviations sum to 32 over 8 values: sample std sqrt(32 / 7) = 2.138
        # (the population std would be 2).
        self.assertAlmostEqual(stats.std([2, 4, 4, 4, 5, 5, 7, 9]), math.sqrt(32.0 / 7.0))
        self.assertAlmostEqual(stats.std([2, 4, 4, 4, 5, 5, 7, 9, None, NAN]), math.sqrt(32.0 / 7.0))

    def test_std_of_one_value_is_zero_and_of_none_is_none(self):
        self.assertEqual(stats.std([3.5]), 0.0)
        self.assertIsNone(stats.std([]))
        self.assertIsNone(stats.std([INF]))

    def test_median_odd_even_unsorted(self):
        self.assertEqual(stats.median([5, 1, 3]), 3)
        self.assertEqual(stats.median([4, 1, 3, 2]), 2.5)
        self.assertEqual(stats.median([7]), 7)
        self.assertEqual(stats.median([9, NAN, 1, None, 5]), 5)

    def test_median_none_without_values(self):
        self.assertIsNone(stats.median([]))
        self.assertIsNone(stats.median([NAN]))


class Ci95(unittest.TestCase):
    def test_none_below_two_values(self):
        self.assertIsNone(stats.ci95([]))
        self.assertIsNone(stats.ci95([1.0]))
        self.assertIsNone(stats.ci95([1.0, NAN, None]))

    def test_two_values_use_t_with_one_degree_of_freedom(self):
        # s = sqrt(2), half-width t * s / sqrt(2) = t_{0.975, 1}.
        self.assertAlmostEqual(stats.ci95([0.0, 2.0]), 12.706)

    def test_ten_values_known_answer(self):
        # 1..10: sample std sqrt(82.5 / 9), t_{0.975, 9} = 2.262.
        expected = 2.262 * math.sqrt(82.5 / 9) / math.sqrt(10)
        self.assertAlmostEqual(stats.ci95(range(1, 11)), expected)

    def test_t_table_end_and_normal_beyond(self):
        # 31 values: 30 degrees of freedom, the last table entry; 32 values: the normal 1.96.
        for n, t in ((31, 2.042), (32, 1.96), (100, 1.96)):
            values = [float(i % 2) for i in range(n)]
            m = sum(values) / n
            s = math.sqrt(sum((x - m) ** 2 for x in values) / (n - 1))
            self.assertAlmostEqual(stats.ci95(values), t * s / math.sqrt(n), msg=str(n))

    def test_constant_values_have_zero_width(self):
        self.assertEqual(stats.ci95([4.0, 4.0, 4.0]), 0.0)


class Formatting(unittest.TestCase):
    def test_missing_and_non_finite_are_a_dash(self):
        for value in (None, NAN, INF, -INF):
            self.assertEqual(stats.fmt(value), "-")

    def test_strings_bools_ints_pass_through(self):
        self.assertEqual(stats.fmt("kalman"), "kalman")
        self.assertEqual(stats.fmt(True), "true")
        self.assertEqual(stats.fmt(False), "false")
        self.assertEqual(stats.fmt(123456789), "123456789")

    def test_floats_have_four_significant_digits(self):
        self.assertEqual(stats.fmt(3.14159265), "3.142")
        self.assertEqual(stats.fmt(12345.678), "1.235e+04")
        self.assertEqual(stats.fmt(0.000123456), "0.0001235")
        self.assertEqual(stats.fmt(2.0), "2")

    def test_fmt_ci(self):
        self.assertEqual(stats.fmt_ci(None, 0.5), "-")
        self.assertEqual(stats.fmt_ci(1.5, None), "1.5")
        self.assertEqual(stats.fmt_ci(1.23456, 0.1), "1.235 ± 0.1")


class Paths(unittest.TestCase):
    DATA = {"a": {"b": 3, "c": None}, "time_to_coverage_s": {"0.9": 164, "0.99": None},
            "world": "default"}

    def test_split_path(self):
        self.assertEqual(stats.split_path("a"), ["a"])
        self.assertEqual(stats.split_path("a.b.c"), ["a", "b", "c"])
        self.assertEqual(stats.split_path("time_to_coverage_s.[0.9]"),
                         ["time_to_coverage_s", "0.9"])
        self.assertEqual(stats.split_path("[0.9].x"), ["0.9", "x"])

    def test_get_path_known_answers(self):
        self.assertEqual(stats.get_path(self.DATA, "a.b"), 3)
        self.assertEqual(stats.get_path(self.DATA, "world"), "default")
        self.assertEqual(stats.get_path(self.DATA, "time_to_coverage_s.[0.9]"), 164)

    def test_get_path_missing_is_none(self):
        self.assertIsNone(stats.get_path(self.DATA, "missing"))
        self.assertIsNone(stats.get_path(self.DATA, "a.missing"))
        self.assertIsNone(stats.get_path(self.DATA, "a.c.deeper"))
        self.assertIsNone(stats.get_path(self.DATA, "time_to_coverage_s.[0.99]"))

    def test_unclosed_bracket_is_an_error(self):
        with self.assertRaises(ValueError):
            stats.split_path("a.[0.9")


if __name__ == "__main__":
    import rosunit
    # Every TestCase of this file; --gtest_output=xml:PATH (from CMakeLists.txt) names the
    # result file, --text prints to the terminal instead.
    rosunit.unitrun("entropy_explorer", "eval_stats", "__main__")
