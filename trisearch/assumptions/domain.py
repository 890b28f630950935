"""The parameters' own domain, so that advice (``to change``, ``--suggest``) stays inside it.

A suggested bound on one parameter, the others kept, is only advice if some value obeying it
is a valid parameter set:

* **hard** (a :class:`~trisearch.params.Params` refuses anything else): every length > 0,
  and Def. 2.2's ``r_safe >= r_rob + e`` (the robot's radius and margin are the robot's);
* **soft** (other checks, which the advice must not break silently): M.1 ``a >= 4/sqrt(3)
  r_rob``, 2.5 ``a <= r_so - r_safe``, 2.6 ``a <= r_st - r_safe`` and ``r_st >= a + r_safe``,
  2.7 ``a <= (r_c - e)/2``.

:func:`advise` turns a bound into advice text: the bound itself when it is inside the domain
(with the checks it would break named), or a sentence saying that no value of that parameter
helps and why (it then reads "would need ..." so that the impossible bound is not offered).

>>> from trisearch.params import Params
>>> advise("r_safe", "<", 0.25, Params())
'no r_safe helps (it would need r_safe < 0.25 m, but Def. 2.2 needs r_safe >= r_rob + e = 0.3 m)'
>>> advise("a", "<", 0.1, Params())
'a < 0.1 m (but M.1 needs a >= 4/sqrt(3) r_rob = 0.5774 m: a smaller robot, or change the map)'
"""

from __future__ import annotations

import math

from trisearch.assumptions.result import fmt_len
from trisearch.params import Params

__all__ = ["LOWER", "UPPER", "advise", "hard_limit", "soft_conflicts"]

UPPER = ("<", "<=")
LOWER = (">", ">=")


def hard_limit(param: str, params: Params) -> tuple[float, str]:
    """The smallest value ``param`` may take (``(0, "...")`` for a length that must be > 0)
    and the rule behind it."""
    if param == "r_safe":
        return params.r_rob + params.e, (f"Def. 2.2 needs r_safe >= r_rob + e = "
                                         f"{fmt_len(params.r_rob + params.e)} m")
    return 0.0, f"{param} must be > 0"


def _in_hard(param: str, rel: str, value: float, params: Params) -> bool:
    if not math.isfinite(value):
        return rel in LOWER
    low, _ = hard_limit(param, params)
    if rel in LOWER:
        return True
    if param == "r_safe":
        return value > low if rel == "<" else value >= low - 1e-12
    return value > low


def soft_conflicts(param: str, rel: str, value: float, params: Params) -> list[str]:
    """The other checks a bound would break, the other parameters kept (texts naming each,
    with its own bound)."""
    p = params
    out: list[str] = []
    if param == "a" and rel in UPPER:
        m1 = 4.0 / math.sqrt(3.0) * p.r_rob
        if value <= m1 * (1 - 1e-12) or (rel == "<" and value <= m1):
            out.append(f"M.1 needs a >= 4/sqrt(3) r_rob = {fmt_len(m1)} m")
    if param == "a" and rel in LOWER:
        for cid, top in (("2.5", p.r_so - p.r_safe), ("2.6", p.r_st - p.r_safe),
                         ("2.7", (p.r_c - p.e) / 2.0)):
            if value > top + 1e-12:
                out.append(f"{cid} needs a <= {fmt_len(top)} m with the present ranges (raise "
                           f"them too)")
    if param == "r_st" and rel in UPPER and value < p.a + p.r_safe - 1e-12:
        out.append(f"2.6 needs r_st >= a + r_safe = {fmt_len(p.a + p.r_safe)} m (a smaller a "
                   f"too: a <= r_st - r_safe)")
    return out


def advise(param: str, rel: str, value: float, params: Params, *,
           fix: str = "a smaller robot, or change the map") -> str:
    """Advice text for the bound ``param rel value`` (metres), inside the domain: the bound and
    the checks it would break, or why no value of ``param`` helps (module doc)."""
    bound = f"{param} {rel} {fmt_len(value)} m"
    if not _in_hard(param, rel, value, params):
        _, why = hard_limit(param, params)
        if value <= 0:
            return f"no {param} helps (it would need {param} {rel} 0 m or less)"
        return f"no {param} helps (it would need {bound}, but {why})"
    clash = soft_conflicts(param, rel, value, params)
    if clash:
        return f"{bound} (but {'; '.join(clash)}: {fix})"
    return bound
