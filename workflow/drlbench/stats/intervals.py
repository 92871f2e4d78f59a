"""Small pure functions over arrays for the protocol's metrics and intervals (Section 3.1)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy import special


def t_interval(values: Sequence[float], confidence: float = 0.95) -> tuple[int, float, float, float, float]:
    """(n, mean, s, low, high) of the Student-t interval x_bar -/+ t_{n-1} s / sqrt(n).

    values: (n,) one number per seed, every one counted: a non-finite value (inf or NaN, e.g. an
    exploding value estimate) is never dropped, so the mean is then inf, -inf or NaN and s and
    the bounds NaN. s is the sample standard deviation (ddof=1) and t_{n-1} the two-sided
    critical value with n-1 degrees of freedom. With n < 2 the spread and the bounds are NaN.
    """
    x = np.asarray(values, dtype=np.float64)
    n = len(x)
    if n == 0:
        return 0, float("nan"), float("nan"), float("nan"), float("nan")
    with np.errstate(invalid="ignore"):  # inf - inf is NaN, as it should be
        mean = float(x.mean())
        if n < 2 or not np.isfinite(x).all():
            return n, mean, float("nan"), float("nan"), float("nan")
        s = float(x.std(ddof=1))
    half = float(t_half_width(s, n, confidence))
    return n, mean, s, mean - half, mean + half


def welch_df(v_a, n_a, v_b, n_b) -> np.ndarray:
    """The Welch-Satterthwaite degrees of freedom of a difference of two means, elementwise:
    df = (v_a + v_b)^2 / (v_a^2 / (n_a - 1) + v_b^2 / (n_b - 1)), v = s^2 / n the squared standard
    error of each mean. Where both v are 0 the formula is 0/0: df is then 1, as scipy's
    ttest_ind_from_stats sets it (a test's t is then +-inf or NaN and an interval's half-width 0,
    whatever df is)."""
    v_a, n_a, v_b, n_b = (np.asarray(x, dtype=np.float64) for x in (v_a, n_a, v_b, n_b))
    with np.errstate(divide="ignore", invalid="ignore"):
        df = (v_a + v_b) ** 2 / (v_a**2 / (n_a - 1) + v_b**2 / (n_b - 1))
    return np.where(np.isnan(df) & (v_a + v_b == 0), 1.0, df)


def t_quantile(q, df):
    """Student's t quantile, elementwise: scipy.stats.t.ppf(q, df), NaN where df <= 0 or is NaN.
    Through scipy.special.stdtrit, which t.ppf calls: scipy.stats takes seconds to import, and
    the aggregate and figure jobs need only this."""
    df = np.asarray(df, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.where(df > 0, special.stdtrit(np.where(df > 0, df, 1.0), q), np.nan)


def t_half_width(s, n, confidence: float = 0.95):
    """Half the Student-t interval of a mean, elementwise: t_{n-1} s / sqrt(n), t_{n-1} the
    two-sided critical value at `confidence` with n - 1 degrees of freedom (n >= 2)."""
    return t_quantile(0.5 + confidence / 2, n - 1) * s / np.sqrt(n)


def t_intervals(mean, s, n, finite, confidence: float = 0.95) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`t_interval` of k samples at once, from each one's statistics: (s, low, high), each (k,),
    low and high = mean -/+ t_{n-1} s / sqrt(n) (t_half_width).

    mean, s, n, finite: (k,) each (or scalars): a sample's mean, its sample standard deviation
    (ddof=1), its size, and whether every value in it is finite. s, low and high are NaN where
    n < 2 or a value is not finite: the mean keeps such a value, the interval has none."""
    defined = (np.asarray(n) >= 2) & np.asarray(finite)
    s = np.where(defined, s, np.nan)
    half = t_half_width(s, np.maximum(n, 2), confidence)
    return s, mean - half, mean + half


def welch_interval(n_a: int, mean_a: float, s_a: float, n_b: int, mean_b: float, s_b: float, confidence: float = 0.95) -> tuple[float, float, float, float]:
    """(d, low, high, df): Welch's Student-t interval for the difference of two independent means,
    d = mean_a - mean_b -/+ t_df sqrt(s_a^2 / n_a + s_b^2 / n_b), with the Welch-Satterthwaite
    degrees of freedom df = (v_a + v_b)^2 / (v_a^2 / (n_a - 1) + v_b^2 / (n_b - 1)), v = s^2 / n.

    From each group's seed count, mean and sample standard deviation (ddof=1), as `aggregate`
    rows hold them. With fewer than 2 seeds in a group the bounds are NaN; with no spread in
    either, both bounds are d (df 1: welch_df)."""
    return tuple(float(x[0]) for x in welch_intervals(*([x] for x in (n_a, mean_a, s_a, n_b, mean_b, s_b)), confidence))


def welch_intervals(n_a, mean_a, s_a, n_b, mean_b, s_b, confidence: float = 0.95) -> tuple[np.ndarray, ...]:
    """`welch_interval` of many pairs at once: each argument (k,) -> (d, low, high, df), each (k,)."""
    n_a, mean_a, s_a, n_b, mean_b, s_b = (np.asarray(x, dtype=np.float64) for x in (n_a, mean_a, s_a, n_b, mean_b, s_b))
    d = mean_a - mean_b
    with np.errstate(divide="ignore", invalid="ignore"):
        v_a, v_b = s_a**2 / n_a, s_b**2 / n_b
        df = welch_df(v_a, n_a, v_b, n_b)
        half = np.where(v_a + v_b == 0, 0.0, t_quantile(0.5 + confidence / 2, df) * np.sqrt(v_a + v_b))
    enough = (n_a >= 2) & (n_b >= 2)
    return d, np.where(enough, d - half, np.nan), np.where(enough, d + half, np.nan), np.where(enough, df, np.nan)
