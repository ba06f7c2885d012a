"""Paired statistics in the standard library: bootstrap CI of a mean and the Wilcoxon signed-rank test.

The signed-rank test follows the usual conventions (those of scipy.stats.wilcoxon with its defaults,
which the tests compare against): zero differences are dropped ('wilcox'), two-sided, no continuity
correction; the exact null distribution when there are at most 50 pairs and neither zeros nor ties,
otherwise the normal approximation with the tie-corrected variance.
"""
import math
import random

EXACT_MAX_PAIRS = 50
# Below this many pairs a percentile bootstrap has too few distinct resamples to mean anything
# (two seeds give three possible means), so no verdict is given, only the numbers.
MIN_PAIRS_FOR_VERDICT = 5
BOOTSTRAP_SEED = 20261215  # fixed, so that a report is the same every time it is made


def mean(values):
    return sum(values) / len(values)


def bootstrap_mean_ci(values, level=0.95, resamples=10000, seed=BOOTSTRAP_SEED):
    """Percentile bootstrap interval of the mean; (low, high)."""
    if not values:
        raise ValueError("bootstrap of no values")
    rng = random.Random(seed)
    n = len(values)
    means = sorted(sum(rng.choices(values, k=n)) / n for _ in range(resamples))
    tail = (1.0 - level) / 2.0
    return _quantile(means, tail), _quantile(means, 1.0 - tail)


def _quantile(sorted_values, q):
    """Linear interpolation between closest ranks (numpy's default 'linear' method)."""
    position = q * (len(sorted_values) - 1)
    low = math.floor(position)
    high = min(low + 1, len(sorted_values) - 1)
    return sorted_values[low] + (sorted_values[high] - sorted_values[low]) * (position - low)


def average_ranks(values):
    """Ranks 1..n of values, ties sharing the mean of their ranks."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    ranks = [0.0] * len(values)
    start = 0
    while start < len(order):
        end = start
        while end + 1 < len(order) and values[order[end + 1]] == values[order[start]]:
            end += 1
        for k in range(start, end + 1):
            ranks[order[k]] = (start + end) / 2.0 + 1.0
        start = end + 1
    return ranks


def signed_rank_test(differences):
    """Two-sided Wilcoxon signed-rank test of paired differences: dict(statistic, p_value, n, method)."""
    has_zero = any(d == 0 for d in differences)
    nonzero = [d for d in differences if d != 0]
    n = len(nonzero)
    if n == 0:
        return {"statistic": 0.0, "p_value": 1.0, "n": 0, "method": "all differences zero"}
    ranks = average_ranks([abs(d) for d in nonzero])
    r_plus = sum(r for r, d in zip(ranks, nonzero) if d > 0)
    r_minus = sum(r for r, d in zip(ranks, nonzero) if d < 0)
    has_ties = len(set(abs(d) for d in nonzero)) < n
    statistic = min(r_plus, r_minus)
    if len(differences) <= EXACT_MAX_PAIRS and not has_zero and not has_ties:
        return {"statistic": statistic, "p_value": _exact_p(n, int(r_plus)), "n": n, "method": "exact"}
    return {"statistic": statistic, "p_value": _normal_p(n, statistic, ranks), "n": n, "method": "normal"}


def _exact_p(n, r_plus):
    """2 * min(P(R+ <= r), P(R+ >= r)) under H0, capped at 1; R+ counted over all 2^n sign patterns."""
    counts = [1] + [0] * (n * (n + 1) // 2)
    for rank in range(1, n + 1):
        for total in range(len(counts) - 1, rank - 1, -1):
            counts[total] += counts[total - rank]
    patterns = 2 ** n
    lower = sum(counts[: r_plus + 1]) / patterns
    upper = sum(counts[r_plus:]) / patterns
    return min(1.0, 2.0 * min(lower, upper))


def _normal_p(n, statistic, ranks):
    expected = n * (n + 1) / 4.0
    variance_times_24 = n * (n + 1) * (2 * n + 1)
    tie_sizes = {}
    for rank in ranks:
        tie_sizes[rank] = tie_sizes.get(rank, 0) + 1
    variance_times_24 -= 0.5 * sum(t * (t * t - 1) for t in tie_sizes.values())
    z = (statistic - expected) / math.sqrt(variance_times_24 / 24.0)
    return math.erfc(abs(z) / math.sqrt(2.0))


def paired_relative_differences(candidate, baseline):
    """(candidate - baseline) / baseline for each key present in both dicts (e.g. seed -> t_err)."""
    keys = sorted(set(candidate) & set(baseline))
    return [(candidate[k] - baseline[k]) / baseline[k] for k in keys if baseline[k] != 0]


def compare(candidate, baseline):
    """Everything the statistics table prints for one config against the baseline."""
    differences = paired_relative_differences(candidate, baseline)
    if len(differences) < 2:
        return {"n": len(differences), "mean": differences[0] if differences else None, "ci": None,
                "p_value": None, "verdict": "too few seeds"}
    low, high = bootstrap_mean_ci(differences)
    test = signed_rank_test(differences)
    if len(differences) < MIN_PAIRS_FOR_VERDICT:
        verdict = f"too few seeds (< {MIN_PAIRS_FOR_VERDICT})"
    else:
        verdict = "improves" if high < 0 else "worse" if low > 0 else "no significant difference"
    return {"n": len(differences), "mean": mean(differences), "ci": (low, high), "p_value": test["p_value"],
            "test": test["method"], "verdict": verdict}
