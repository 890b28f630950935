"""The search-time distribution: the exact chain's P[T <= k] beside the Monte-Carlo ECDF.

``trisearch markov --plot FILE.png`` draws the exact cumulative distribution of the number of
loops T (transient analysis of the chain, trisearch.markov.analysis) as a step line, and the
empirical distribution of T over ``n`` seeded runs of the same configuration with its
Dvoretzky-Kiefer-Wolfowitz band: with probability >= 1 - alpha the true CDF lies within
eps = sqrt(ln(2 / alpha) / (2 n)) of the ECDF everywhere, so an exact CDF that leaves the band
says the chain and the simulator disagree.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

__all__ = ["dkw_epsilon", "ecdf", "outside_band", "plot_cdf"]


def dkw_epsilon(n: int, alpha: float = 0.05) -> float:
    """Half-width of the DKW band of an ECDF of ``n`` samples at level 1 - ``alpha``."""
    if n < 1 or not 0 < alpha < 1:
        raise ValueError(f"dkw_epsilon needs n >= 1 and 0 < alpha < 1, got {n}, {alpha}")
    return math.sqrt(math.log(2.0 / alpha) / (2.0 * n))


def ecdf(samples: Sequence[int], ks: np.ndarray) -> np.ndarray:
    """F_n(k) = #{T_i <= k} / n for every k of ``ks``."""
    s = np.sort(np.asarray(samples))
    return np.searchsorted(s, ks, side="right") / max(len(s), 1)


def outside_band(exact: np.ndarray, samples: Sequence[int], alpha: float = 0.05) -> int:
    """How many k (0 .. len(exact) - 1) put the exact CDF outside the DKW band of the samples."""
    ks = np.arange(len(exact))
    return int(np.sum(np.abs(exact - ecdf(samples, ks)) > dkw_epsilon(len(samples), alpha)))


def plot_cdf(exact: np.ndarray, samples: Sequence[int], path: str | Path, *, title: str,
             alpha: float = 0.05) -> None:
    """Draw the exact CDF, the ECDF of ``samples`` and its DKW band into ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from trisearch.plotting.mapview import save_figure

    top = max(len(exact) - 1, int(max(samples)) if len(samples) else 0)
    ks = np.arange(top + 1)
    full = np.concatenate([exact, np.full(top + 1 - len(exact), exact[-1] if len(exact)
                                          else 0.0)])
    emp = ecdf(samples, ks)
    eps = dkw_epsilon(len(samples), alpha)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.fill_between(ks, np.clip(emp - eps, 0, 1), np.clip(emp + eps, 0, 1), step="post",
                    color="#1f77b4", alpha=0.2,
                    label=f"DKW band, {100 * (1 - alpha):g} % (eps = {eps:.3f})")
    ax.step(ks, emp, where="post", color="#1f77b4", lw=1.2,
            label=f"Monte-Carlo ECDF, {len(samples)} seeded runs")
    ax.step(ks, full, where="post", color="#d62728", lw=1.6, ls="--",
            label="exact chain, P[T <= k]")
    ax.set_xlabel("loops k")
    ax.set_ylabel("P[T <= k]")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title(title, fontsize=10)
    ax.legend(loc="upper left", fontsize=8)
    save_figure(fig, path)
