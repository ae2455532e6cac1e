"""Paired statistics over road seeds: the normalised objective and metric changes.

The replication unit is the road seed: for a group of scenarios (a road family) a
controller's per-episode value is paired with the reference strut's value on the
same scenario and seed, averaged over the group's scenarios seed by seed, and the
95 % interval is Student's t over those per-seed means. The seeds are random draws of
the road realisation (ISO profile, sine phase, bump period), so the intervals describe
road-realisation sampling uncertainty for a fixed set of roads.

Several families together (the report's ``all``) are combined by stratification
(:func:`stratified`): each family's mean and variance over its own seeds, weighted
(equal weights by default) into one mean with the Welch-Satterthwaite degrees of
freedom; seeds of different families are never paired with each other.

* objective: 100 (R - R_ref) / |R_ref| per episode (R the episode return): 0 for
  the reference, higher is better (:func:`objective`);
* ratio metrics: ln(m / m_ref) per episode, averaged, reported as 100 (e^x - 1) %
  (a geometric-mean change; lower is better for every metric here);
* difference metrics (zero for a passive strut): m - m_ref in the metric's unit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

import numpy as np

__all__ = ["Estimate", "change", "estimate", "objective", "paired_difference", "per_seed",
           "stratified", "t_interval"]

Row = Mapping[str, Any]


class Estimate(tuple):
    """``(mean, low, high)`` of a per-seed mean with its t-interval (NaN bounds when
    fewer than two seeds), plus the number of seeds ``n``."""

    def __new__(cls, mean: float, low: float, high: float, n: int) -> Estimate:
        obj = super().__new__(cls, (mean, low, high))
        obj.n = n
        return obj

    @property
    def mean(self) -> float:
        return self[0]

    @property
    def low(self) -> float:
        return self[1]

    @property
    def high(self) -> float:
        return self[2]

    def excludes(self, value: float = 0.0) -> bool:
        """True when the whole interval lies on one side of ``value``."""
        return bool(math.isfinite(self.low) and (self.low > value or self.high < value))

    def map(self, f: Callable[[float], float]) -> Estimate:
        """The estimate through a monotone increasing map (e.g. log ratio -> %)."""
        return Estimate(f(self.mean), f(self.low), f(self.high), self.n)


def t_interval(values: Iterable[float], level: float = 0.95) -> Estimate:
    """Mean and Student-t interval of per-seed values (non-finite values dropped)."""
    from scipy import stats

    x = np.asarray(list(values), dtype=np.float64)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    mean = float(np.mean(x))
    if x.size < 2:
        return Estimate(mean, math.nan, math.nan, 1)
    half = float(stats.t.ppf(0.5 + level / 2.0, x.size - 1) * np.std(x, ddof=1)
                 / math.sqrt(x.size))
    return Estimate(mean, mean - half, mean + half, int(x.size))


def stratified(groups: Mapping[str, Iterable[float]], weights: Mapping[str, float] | None = None,
               level: float = 0.95) -> Estimate:
    """The weighted mean of group means with its interval (stratified estimate).

    Each group (a road family) contributes its mean m_g and sample variance s_g^2 over
    its own n_g values (non-finite values dropped); the estimate is sum w_g m_g with
    variance sum w_g^2 s_g^2 / n_g, the weights normalised to sum to one (default
    equal), and the interval is Student's t with the Welch-Satterthwaite degrees of
    freedom. ``n`` is the total number of values used. A group with no value makes
    the estimate NaN; one with a single value gives a mean without an interval.

    Args:
        groups: Group name -> its values (e.g. per-seed means of one family).
        weights: Group name -> weight (default: equal weights).
        level: Confidence level.
    """
    from scipy import stats

    data = {g: np.asarray([v for v in vals if math.isfinite(v)], dtype=np.float64)
            for g, vals in groups.items()}
    if not data:
        return Estimate(math.nan, math.nan, math.nan, 0)
    w = {g: 1.0 for g in data} if weights is None else {g: float(weights[g]) for g in data}
    total = sum(w.values())
    n = int(sum(x.size for x in data.values()))
    if any(x.size == 0 for x in data.values()) or total <= 0:
        return Estimate(math.nan, math.nan, math.nan, n)
    mean = float(sum(w[g] / total * float(np.mean(x)) for g, x in data.items()))
    if any(x.size < 2 for x in data.values()):
        return Estimate(mean, math.nan, math.nan, n)
    parts = {g: (w[g] / total) ** 2 * float(np.var(x, ddof=1)) / x.size
             for g, x in data.items()}
    var = sum(parts.values())
    if var == 0.0:
        return Estimate(mean, mean, mean, n)
    df = var ** 2 / sum(a * a / (data[g].size - 1) for g, a in parts.items())
    half = float(stats.t.ppf(0.5 + level / 2.0, df) * math.sqrt(var))
    return Estimate(mean, mean - half, mean + half, n)


def _index(rows: Sequence[Row], controller: str) -> dict[tuple[str, int], Row]:
    return {(r["case"], int(r["seed"])): r for r in rows if r["controller"] == controller}


def per_seed(rows: Sequence[Row], controller: str, reference: str,
             pair: Callable[[Row, Row], float], cases: Iterable[str] | None = None
             ) -> dict[int, float]:
    """Per-seed mean over cases of ``pair(controller_row, reference_row)``.

    Args:
        rows: Episode rows of one plant (``controller``, ``case``, ``seed`` and values).
        controller: The controller's key.
        reference: The reference's key (paired by case and seed).
        pair: The paired per-episode value (non-finite values are skipped).
        cases: Restrict to these cases (None: every case of the controller).
    """
    ref = _index(rows, reference)
    wanted = None if cases is None else set(cases)
    acc: dict[int, list[float]] = {}
    for key, r in _index(rows, controller).items():
        if (wanted is not None and key[0] not in wanted) or key not in ref:
            continue
        v = pair(r, ref[key])
        if math.isfinite(v):
            acc.setdefault(key[1], []).append(v)
    return {k: float(np.mean(v)) for k, v in sorted(acc.items())}


Cases = Iterable[str] | Mapping[str, Iterable[str]] | None
"""The scenarios an estimate averages over: None (every case of the controller), the
cases of one group, or strata (family -> its cases) combined by :func:`stratified`."""


def estimate(rows: Sequence[Row], controller: str, reference: str,
             pair: Callable[[Row, Row], float], cases: Cases = None,
             level: float = 0.95) -> Estimate:
    """Mean of a paired per-episode value with its interval over seeds.

    One group of cases: Student's t over the per-seed means (:func:`t_interval`).
    Strata (a mapping of family -> cases with more than one family): each family's
    per-seed means separately, combined by :func:`stratified` with equal weights.
    """
    if isinstance(cases, Mapping):
        if len(cases) == 1:
            cases = next(iter(cases.values()))
        else:
            return stratified({g: per_seed(rows, controller, reference, pair, c).values()
                               for g, c in cases.items()}, level=level)
    return t_interval(per_seed(rows, controller, reference, pair, cases).values(), level)


def objective_pair(r: Row, ref: Row) -> float:
    """100 (R - R_ref) / |R_ref| of one episode [%]."""
    return 100.0 * (r["return"] - ref["return"]) / abs(ref["return"])


def objective(rows: Sequence[Row], controller: str, reference: str = "passive",
              cases: Cases = None, level: float = 0.95) -> Estimate:
    """The normalised objective of a controller over cases [%], with its interval."""
    return estimate(rows, controller, reference, objective_pair, cases, level)


def log_ratio(metric: str) -> Callable[[Row, Row], float]:
    """Paired ln(m / m_ref) (NaN unless both are > 0)."""
    def pair(r: Row, ref: Row) -> float:
        a, b = r[metric], ref[metric]
        return math.log(a / b) if a > 0 and b > 0 else math.nan
    return pair


def difference(metric: str) -> Callable[[Row, Row], float]:
    """Paired m - m_ref."""
    return lambda r, ref: r[metric] - ref[metric]


def change(rows: Sequence[Row], controller: str, metric: str, kind: str,
           reference: str = "passive", cases: Cases = None,
           level: float = 0.95) -> Estimate:
    """Change of a metric against the reference: % for ``kind="ratio"`` (geometric
    mean), the metric's unit for ``kind="diff"``."""
    if kind == "ratio":
        return estimate(rows, controller, reference, log_ratio(metric), cases,
                        level).map(lambda x: 100.0 * math.expm1(x))
    if kind == "diff":
        return estimate(rows, controller, reference, difference(metric), cases, level)
    raise ValueError(f"kind={kind!r} is not one of ['ratio', 'diff']")


def mean_value(rows: Sequence[Row], controller: str, metric: str,
               cases: Cases = None, level: float = 0.95) -> Estimate:
    """Per-seed mean of a metric's value itself (e.g. seconds on the stops)."""
    return estimate(rows, controller, controller, lambda r, _: r[metric], cases, level)


def paired_difference(rows: Sequence[Row], a: str, b: str, cases: Cases = None,
                      reference: str = "passive", level: float = 0.95,
                      pair: Callable[[Row, Row], float] = objective_pair) -> Estimate:
    """Objective of controller a minus that of b [% points], paired by case and seed
    (stratified over families for strata), with its interval; ``pair``: another paired
    score against the reference than the objective (e.g. one axle's share of it)."""
    def diff_seeds(cs: Iterable[str] | None) -> list[float]:
        cs = None if cs is None else list(cs)
        oa = per_seed(rows, a, reference, pair, cs)
        ob = per_seed(rows, b, reference, pair, cs)
        return [oa[k] - ob[k] for k in oa if k in ob]

    if isinstance(cases, Mapping) and len(cases) > 1:
        return stratified({g: diff_seeds(c) for g, c in cases.items()}, level=level)
    if isinstance(cases, Mapping):
        cases = next(iter(cases.values()))
    return t_interval(diff_seeds(cases), level)
