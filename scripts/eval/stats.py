"""Small statistics and number formatting shared by the experiments (no scipy needed)."""
import math

# Two-sided 95 % Student t quantiles t_{0.975, df} for df = 1..30; beyond that the normal 1.96
# is within 2 %.
_T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
         2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
         2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def finite(values):
    return [float(v) for v in values if v is not None and math.isfinite(float(v))]


def mean(values):
    v = finite(values)
    return sum(v) / len(v) if v else None


def std(values):
    """Sample standard deviation (n - 1), the one convention of every script: the spread of a
    quantity over runs or seeds. 0 for a single value, None for none. (A results JSON's "std" is
    another quantity: the spread of one run's per-step samples, over all its steps.)"""
    v = finite(values)
    if not v:
        return None
    if len(v) == 1:
        return 0.0
    m = sum(v) / len(v)
    return math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))


def median(values):
    v = sorted(finite(values))
    if not v:
        return None
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def ci95(values):
    """Half-width of the 95 % confidence interval of the mean (Student t, sample std); None for
    fewer than two values."""
    v = finite(values)
    n = len(v)
    if n < 2:
        return None
    s = std(v)
    t = _T975[n - 2] if n - 1 <= len(_T975) else 1.96
    return t * s / math.sqrt(n)


def fmt(value):
    """How every number appears in report.md: 4 significant digits, '-' when missing."""
    if value is None:
        return "-"
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float) and not math.isfinite(value):
        return "-"
    return "%.4g" % value


def fmt_ci(m, half):
    if m is None:
        return "-"
    return fmt(m) if half is None else "%s ± %s" % (fmt(m), fmt(half))


def get_path(data, path):
    """data["a"]["b"] for path "a.b" (keys may contain dots when quoted with []: a.[0.9])."""
    node = data
    for key in split_path(path):
        if node is None:
            return None
        node = node.get(key)
    return node


def split_path(path):
    keys, i = [], 0
    while i < len(path):
        if path[i] == "[":
            j = path.index("]", i)
            keys.append(path[i + 1:j])
            i = j + 2
        else:
            j = path.find(".", i)
            j = len(path) if j < 0 else j
            keys.append(path[i:j])
            i = j + 1
    return keys
