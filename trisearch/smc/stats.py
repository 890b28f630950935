"""The statistics of ``trisearch smc``: Wald's sequential probability ratio test and fixed-size
Clopper–Pearson and Okamoto (Chernoff–Hoeffding) estimates of a probability.

**SPRT** (Wald 1945; Younes and Simmons 2002 for its use in model checking).  A property
``P>=θ [φ]`` is tested with an *indifference region* ``(θ - δ, θ + δ)``: H0 ``p >= θ + δ``
against H1 ``p <= θ - δ``.  After ``n`` runs with ``m`` satisfying φ the log likelihood ratio
is ``λ = m ln(p1/p0) + (n - m) ln((1 - p1)/(1 - p0))`` (``p0 = θ + δ``, ``p1 = θ - δ``); the
test stops with *fails* when ``λ >= ln((1 - β)/α)`` and with *holds* when
``λ <= ln(β/(1 - α))``.  Then P(answer *fails* | p >= θ + δ) <= α and P(answer *holds* |
p <= θ - δ) <= β (Wald's bounds, up to his small overshoot approximation).  For ``P<=θ``
the roles swap.  Inside the indifference region either answer may come, with no bound.

**Okamoto** (1959, the Chernoff–Hoeffding bound): ``n >= ln(2/(1-c)) / (2 ε²)`` runs give
P(|p̂ - p| > ε) <= 1 - c, whatever p.  **Clopper–Pearson** (1934): the exact binomial interval
from the beta quantiles (``scipy.stats.beta``); its fixed size is the least n whose widest
interval (at m = n/2) has half-width <= ε.

>>> okamoto_runs(0.95, 0.01)
18445
>>> lo, hi = clopper_pearson(5, 10, 0.95)
>>> round(lo, 4), round(hi, 4)
(0.1871, 0.8129)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from trisearch.errors import InputError

__all__ = ["SPRT", "clopper_pearson", "clopper_pearson_runs", "okamoto_runs",
           "okamoto_width"]


def _check_unit(name: str, value: float, *, open_right: bool = True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not math.isfinite(value) or not 0.0 < value < 1.0:
        raise InputError(f"{name} must lie strictly between 0 and 1, got {value!r:.40}")
    return float(value)


def clopper_pearson(m: int, n: int, confidence: float) -> tuple[float, float]:
    """The two-sided Clopper–Pearson interval of ``m`` successes in ``n`` runs."""
    from scipy.stats import beta

    a = 1.0 - _check_unit("--confidence", confidence)
    if n < 1:
        return (0.0, 1.0)
    lo = 0.0 if m == 0 else float(beta.ppf(a / 2, m, n - m + 1))
    hi = 1.0 if m == n else float(beta.ppf(1 - a / 2, m + 1, n - m))
    return (lo, hi)


def okamoto_runs(confidence: float, width: float) -> int:
    """Runs for P(|p̂ - p| > ``width``) <= 1 - ``confidence`` (Chernoff–Hoeffding)."""
    c, w = _check_unit("--confidence", confidence), _check_unit("--half-width", width)
    return math.ceil(math.log(2.0 / (1.0 - c)) / (2.0 * w * w))


def okamoto_width(runs: int, confidence: float) -> float:
    """The half-width ε that ``runs`` runs give at ``confidence`` (Chernoff–Hoeffding)."""
    c = _check_unit("--confidence", confidence)
    return math.sqrt(math.log(2.0 / (1.0 - c)) / (2.0 * runs))


def _cp_half_width(n: int, confidence: float) -> float:
    """The widest Clopper–Pearson half-width over m (at the middle, m near n/2)."""
    return max((lambda lo_hi: (lo_hi[1] - lo_hi[0]) / 2)(clopper_pearson(m, n, confidence))
               for m in {n // 2, (n + 1) // 2})


def clopper_pearson_runs(confidence: float, width: float) -> int:
    """The least n whose every Clopper–Pearson interval has half-width <= ``width``."""
    hi = okamoto_runs(confidence, width)
    lo = 1
    while lo < hi:  # the widest half-width falls as n grows
        mid = (lo + hi) // 2
        if _cp_half_width(mid, confidence) <= width:
            hi = mid
        else:
            lo = mid + 1
    return lo


@dataclass
class SPRT:
    """Wald's test of ``p >= threshold`` (``upper``) or ``p <= threshold`` with half-width
    ``delta`` of the indifference region; feed it outcomes in index order with :meth:`add`."""

    threshold: float
    delta: float
    alpha: float
    beta: float
    upper: bool = True
    runs: int = 0
    successes: int = 0
    llr: float = 0.0

    def __post_init__(self) -> None:
        for name in ("alpha", "beta", "delta"):
            _check_unit(f"--{name}", getattr(self, name))
        t, d = self.threshold, self.delta
        if not (0.0 < t - d and t + d < 1.0):
            raise InputError(f"--delta {d:g}: the indifference region ({t - d:g}, {t + d:g}) "
                             f"around the bound {t:g} must lie inside (0, 1): give a smaller "
                             f"--delta")
        p0, p1 = (t + d, t - d)  # H0: p >= p0 (the upper side); H1: p <= p1
        self._win, self._lose = math.log(p1 / p0), math.log((1 - p1) / (1 - p0))
        self._a = math.log((1 - self.beta) / self.alpha)  # upper side rejected at or above
        self._b = math.log(self.beta / (1 - self.alpha))  # upper side accepted at or below
        if not self.upper:  # for p <= t, H0 is the lower side: alpha and beta swap
            self._a = math.log((1 - self.alpha) / self.beta)
            self._b = math.log(self.alpha / (1 - self.beta))

    def add(self, success: bool) -> str | None:
        """One more outcome; ``"holds"``, ``"fails"`` once decided, else None."""
        self.runs += 1
        self.successes += bool(success)
        self.llr += self._win if success else self._lose
        return self.decision()

    def decision(self) -> str | None:
        """``holds`` / ``fails`` once the ratio leaves the continuation region, else None."""
        if self.llr >= self._a:  # evidence for p <= t - d
            return "fails" if self.upper else "holds"
        if self.llr <= self._b:  # evidence for p >= t + d
            return "holds" if self.upper else "fails"
        return None
