"""The Storm cross-check: the same DTMC in Storm's explicit DRN format, checked by stormpy.

The chain goes to Storm as data (``to_drn``: exact rational probabilities, labels ``init``,
``absorbed``, ``success``, and a state reward ``steps`` of 1 on every non-absorbing state), so
Storm computes its own answers with its own algorithms:

* ``P=? [F "absorbed"]``: probability of absorption (Storm's graph analysis decides 0/1
  states itself);
* ``R{"steps"}=? [F "absorbed"]``: expected loops to absorption (infinite when absorption
  has probability < 1);
* ``P=? [F<=k "absorbed"]``: the absorption-time distribution at a few ``k``.

stormpy is imported lazily; without it :class:`StormUnavailable` says how to install it.
Storm's default "sound" environment is used with precision ``1e-10`` (relative), so its
answer comes with sound lower/upper bounds.
"""

from __future__ import annotations

import math
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from trisearch.errors import InputError
from trisearch.markov.chain import SUCCESS, MarkovChain

__all__ = ["StormResult", "StormUnavailable", "build_drn_model", "import_stormpy", "storm_check",
           "to_drn"]


class StormUnavailable(InputError):
    """stormpy is not installed."""


def import_stormpy():  # type: ignore[no-untyped-def]
    """``import stormpy``, or :class:`StormUnavailable` with the install command."""
    try:
        import stormpy
    except ImportError as exc:
        raise StormUnavailable(f"the Storm cross-check needs stormpy ({exc}); install it with "
                               f"`pip install stormpy` (or the test extra)") from None
    return stormpy


def to_drn(chain: MarkovChain) -> str:
    """The chain as Storm DRN text (explicit DTMC, exact rationals)."""
    absorbing = chain.absorbing
    lines = ["// trisearch: Theorem 3.1 chain, "
             f"{chain.algorithm} situation {chain.situation}, {chain.robots} robot(s), "
             f"map {chain.map_name}", "@type: DTMC", "@parameters", "", "@reward_models",
             "steps", "@nr_states", str(chain.n_states), "@nr_choices", str(chain.n_states),
             "@model"]
    indptr, indices, numer, denom = chain.indptr, chain.indices, chain.numer, chain.denom
    for s in range(chain.n_states):
        labels = []
        if s == 0:
            labels.append("init")
        if absorbing[s]:
            labels.append("absorbed")
            if chain.stop[s] in SUCCESS:
                labels.append("success")
        reward = 0 if absorbing[s] else 1
        lines.append(f"state {s} [{reward}] {' '.join(labels)}".rstrip())
        lines.append("\taction 0")
        d = int(denom[s])
        for k in range(int(indptr[s]), int(indptr[s + 1])):
            num = int(numer[k])
            p = "1" if num == d else f"{num}/{d}"
            lines.append(f"\t\t{int(indices[k])} : {p}")
    return "\n".join(lines) + "\n"


def build_drn_model(text: str, drn_path: str | Path | None = None):  # type: ignore[no-untyped-def]
    """Storm's model of DRN ``text`` (written to ``drn_path`` too, when given)."""
    stormpy = import_stormpy()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(drn_path) if drn_path is not None else Path(tmp) / "chain.drn"
        path.write_text(text, encoding="ascii")
        return stormpy.build_model_from_drn(str(path))


@dataclass
class StormResult:
    """Storm's values for the initial state."""

    absorption_probability: float
    success_probability: float
    expected_loops: float
    expected_bounds: tuple[float, float] | None
    cdf: dict[int, float] = field(default_factory=dict)  # k -> P(T <= k)
    states: int = 0
    transitions: int = 0
    seconds: float = 0.0
    version: str = ""

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        def num(x: float) -> float | str | None:
            return None if math.isnan(x) else x if math.isfinite(x) else "inf"

        return {"absorption_probability": num(self.absorption_probability),
                "success_probability": num(self.success_probability),
                "expected_loops": num(self.expected_loops),
                "expected_bounds": None if self.expected_bounds is None else
                [num(b) for b in self.expected_bounds],
                "cdf": {str(k): v for k, v in self.cdf.items()}, "states": self.states,
                "transitions": self.transitions, "seconds": round(self.seconds, 6),
                "stormpy": self.version}


def storm_check(chain: MarkovChain, *, ks: Sequence[int] = (), precision: float = 1e-10,
                drn_path: str | Path | None = None) -> StormResult:
    """Build ``chain`` in Storm (via DRN) and check absorption, expected loops, P(T <= k);
    a chain cut at a horizon (MarkovChain.horizon) gets P(T <= k) for k <= horizon only (the
    rest nan)."""
    stormpy = import_stormpy()
    import stormpy.environments as envs

    t0 = time.perf_counter()
    model = build_drn_model(to_drn(chain), drn_path)
    env = envs.sound()
    env.solver().native().precision = stormpy.Rational(f"{precision!r}")
    init = int(next(iter(model.initial_states)))

    def value(formula: str) -> tuple[float, tuple[float, float] | None]:
        prop = stormpy.parse_properties(formula)[0]
        res = stormpy.model_checking(model, prop, environment=env)
        v = float(res.get_value(init))
        bounds = None
        if res.has_lower_bounds() and res.has_upper_bounds():
            bounds = (float(res.get_lower_bound(init)), float(res.get_upper_bound(init)))
        return v, bounds

    # a label no state carries is unknown to Storm: then the event is ``false``
    absorbed = '"absorbed"' if chain.n_absorbing else "false"
    success = '"success"' if _has_success(chain) else "false"
    p_abs = p_succ = exp = math.nan
    bounds = None
    if chain.horizon is None:
        p_abs, _ = value(f"P=? [F {absorbed}]")
        p_succ, _ = value(f"P=? [F {success}]")
        exp, bounds = value(f'R{{"steps"}}=? [F {absorbed}]')
    else:
        ks = [k for k in ks if k <= chain.horizon]
    cdf = {int(k): value(f"P=? [F<={int(k)} {absorbed}]")[0] for k in ks}
    return StormResult(absorption_probability=p_abs, success_probability=p_succ,
                       expected_loops=exp, expected_bounds=bounds, cdf=cdf,
                       states=int(model.nr_states), transitions=int(model.nr_transitions),
                       seconds=time.perf_counter() - t0,
                       version=str(getattr(stormpy, "__version__", "")))


def _has_success(chain: MarkovChain) -> bool:
    return bool(np.any([s in SUCCESS for s in chain.stop]))
