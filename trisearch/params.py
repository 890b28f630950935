"""One typed parameter object for the paper's ranges, radii and motion limits (§2, §3.3).

Defaults and their sources
--------------------------
The paper gives no numbers; it says its parameters are "based on the Pioneer 3-DX robot as in
[Yang, 2017d]" (§4.1).  We take:

* ``r_rob = 0.25 m``: the P3-DX radius (our assumption: §4.1 names the robot, not its size).
* ``e = 0.05 m``: an error margin (our choice; the paper names e but gives no value).
* ``r_safe = r_rob + e = 0.30 m``: the smallest value Def. 2.2 allows.
* ``a = 1.0 m``: grid side (our choice; one move is one edge).
* ``r_st = r_so = a + r_safe = 1.30 m``: the smallest values Ass. 2.5 and 2.6 allow.
* ``r_c = 2a + e = 2.05 m``: the smallest value Ass. 2.7 allows.
* ``t_c = 0.1 s``: time for the 'choose' step ("small", §2; our choice).
* translation ``1.2 m/s``, ``0.3 m/s^2``; rotation ``60 deg/s``, ``90 deg/s^2``: figures seen for a
  P3-DX (our assumption: §4.1 names the robot, gives no figure); used for the trapezoidal
  profiles of §3.3.
* the BFS time budget of §3.2 and Def. 2.4 ("the current time in making choice ... will be
  compared with t_c - t_p"): the paper says t_c is "small but enough for only a few check
  loops and the path generation".  We model it as ``bfs_budget = floor((t_c - t_p) *
  check_rate)`` vertex checks in the choose phase of a loop (at least 1), with ``t_p = 0.05 s``
  for path generation and ``check_rate = 200`` checks per second, *our stated assumption* that
  turns "a few check loops" into 10 checks at the default t_c = 0.1 s.  A robot whose search is
  unfinished then stays and "in the movement step it will continue its calculation until the
  next loop k+1" (§3.2): ``move_checks(T) = floor(T * check_rate)`` more checks, T the loop's
  movement phase (the slowest robot's rotation + translation, §3.3; T = 0 when every robot
  stays: the next loop starts at once).  ``max_bfs_checks = "auto"`` (default) is that rule; an
  integer N fixes the budget to N checks per loop in all (no movement-phase checks); ``None``
  (``"none"`` in files and flags) is unbounded (the first version's default).

Example
-------
>>> p = Params()
>>> p.r_safe
0.3
>>> Params.from_mapping({"a": 2.0}).a
2.0
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path
from typing import Any

from trisearch.errors import InputError
from trisearch.io import bounded, loads_toml, read_text

__all__ = ["Params", "PARAM_DOCS", "PARAM_MAX", "PARAM_MIN", "PARAM_SOURCES"]

#: Every non-zero length parameter lies in [PARAM_MIN, PARAM_MAX] metres: from a micrometre
#: to a thousand kilometres (beyond them the geometry's floating point breaks down).
PARAM_MIN = 1e-6
PARAM_MAX = 1e6
_LENGTHS = frozenset({"a", "r_rob", "e", "r_safe", "r_st", "r_so", "r_c"})
#: Every other parameter (times, speeds, rates) is at most this.
_ANY_MAX = 1e12

#: One line per parameter: what the paper calls it and the unit.
PARAM_DOCS: dict[str, str] = {
    "a": "side length of the T grid, one move (m)",
    "r_rob": "robot radius r_rob (m)",
    "e": "error margin e (m)",
    "r_safe": "safe distance r_safe >= r_rob + e, Def. 2.2 (m)",
    "r_st": "sensing range for targets r_st (m)",
    "r_so": "sensing range for obstacles r_so (m)",
    "r_c": "communication range r_c (m)",
    "t_c": "time for the 'choose' step t_c (s)",
    "v_max": "maximum translation speed (m/s)",
    "acc_max": "translation acceleration (m/s^2)",
    "omega_max": "maximum rotation speed (rad/s)",
    "alpha_max": "rotation acceleration (rad/s^2)",
    "t_p": "time for path generation t_p (s); the BFS may check until t_c - t_p",
    "check_rate": "vertex checks per second of the robot's computer (our assumption)",
    "max_bfs_checks": "BFS checks per loop: auto = floor((t_c - t_p) * check_rate) in the "
    "choose phase + floor(T_move * check_rate) in the movement phase (§3.2); an integer N = N "
    "per loop in all; none = unbounded",
}

#: Where each default comes from ("paper" = stated in the paper; otherwise our source/choice).
PARAM_SOURCES: dict[str, str] = {
    "a": "our assumption (a 1 m grid; the paper gives no value)",
    "r_rob": "our assumption: the Pioneer 3-DX radius (§4.1 names the robot, not its size)",
    "e": "our assumption (§2 names e, gives no value)",
    "r_safe": "the paper's Def. 2.2: the smallest value it allows (r_rob + e)",
    "r_st": "the paper's Ass. 2.6: the smallest value it allows (a + r_safe)",
    "r_so": "the paper's Ass. 2.5: the smallest value it allows (a + r_safe)",
    "r_c": "the paper's Ass. 2.7: the smallest value it allows (2a + e)",
    "t_c": "our assumption ('small', §2)",
    "v_max": "our assumption: a Pioneer 3-DX figure (§4.1 names the robot, gives no figure)",
    "acc_max": "our assumption: a Pioneer 3-DX figure (§4.1 names the robot, gives no figure)",
    "omega_max": "our assumption: a Pioneer 3-DX figure (§4.1 names the robot, gives no "
    "figure)",
    "alpha_max": "our assumption: a Pioneer 3-DX figure (§4.1 names the robot, gives no "
    "figure)",
    "t_p": "our assumption (§2 names t_p, gives no value)",
    "check_rate": "our assumption: 'a few check loops' per t_c (§2) = 10 at t_c = 0.1 s",
    "max_bfs_checks": "the paper's §3.2 ('continue its calculation' in the movement step) and "
    "Def. 2.4: floor((t_c - t_p) * check_rate) + floor(T_move * check_rate)",
}


@dataclass(frozen=True)
class Params:
    """The paper's parameters.  All lengths in metres, times in seconds, angles in radians."""

    a: float = 1.0
    r_rob: float = 0.25
    e: float = 0.05
    r_safe: float = 0.30
    r_st: float = 1.30
    r_so: float = 1.30
    r_c: float = 2.05
    t_c: float = 0.1
    v_max: float = 1.2
    acc_max: float = 0.3
    omega_max: float = math.radians(60.0)
    alpha_max: float = math.radians(90.0)
    t_p: float = 0.05
    check_rate: float = 200.0
    max_bfs_checks: int | str | None = "auto"

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "max_bfs_checks":
                if value is not None and value != "auto" and (
                    isinstance(value, bool) or not isinstance(value, int) or value < 1
                    or value > 10**12
                ):
                    raise InputError(
                        f"parameter max_bfs_checks must be a positive integer (at most 10^12), "
                        f"auto or none, got {bounded(value)}"
                    )
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(f"parameter {f.name} must be a number, got {bounded(value)}")
            if isinstance(value, int) and value.bit_length() > 64:
                raise InputError(f"parameter {f.name} {bounded(value)} is too large (at most "
                                 f"{PARAM_MAX:g})")
            if not math.isfinite(value):
                raise InputError(f"parameter {f.name} must be finite, got {value!r}")
            if f.name in ("e", "t_c", "t_p"):
                if value < 0:
                    raise InputError(f"parameter {f.name} must be >= 0, got {value!r}")
            elif value <= 0:
                raise InputError(f"parameter {f.name} must be > 0, got {value!r}")
            if f.name in _LENGTHS and value != 0 and not PARAM_MIN <= value <= PARAM_MAX:
                raise InputError(f"parameter {f.name} = {value:g} m is outside the sane range "
                                 f"[{PARAM_MIN:g}, {PARAM_MAX:g}] m")
            if value > _ANY_MAX:
                raise InputError(f"parameter {f.name} = {value:g} is larger than {_ANY_MAX:g}")
        if self.r_safe < self.r_rob + self.e - 1e-12:
            raise InputError(f"Def. 2.2 needs r_safe >= r_rob + e, got r_safe = {self.r_safe} < "
                             f"{self.r_rob} + {self.e}")

    @property
    def bfs_budget(self) -> int | None:
        """Checks the BFS may do in a loop's choose phase, until t_c - t_p (§3.2, Def. 2.4);
        None = unbounded."""
        if self.max_bfs_checks == "auto":
            return max(1, math.floor((self.t_c - self.t_p) * self.check_rate + 1e-9))
        return self.max_bfs_checks  # type: ignore[return-value]

    def move_checks(self, seconds: float) -> int:
        """Checks an unfinished BFS goes on doing during a movement phase of ``seconds``
        (§3.2: "in the movement step it will continue its calculation until the next loop"),
        at the same rate: floor(seconds * check_rate) with the ``auto`` budget; 0 with a fixed
        budget (``--bfs-budget N``: N checks per loop in all) or none (nothing is unfinished)."""
        if self.max_bfs_checks != "auto" or seconds <= 0:
            return 0
        return math.floor(seconds * self.check_rate + 1e-9)

    # -- construction -----------------------------------------------------------------------
    @classmethod
    def from_mapping(cls, data: dict[str, Any], *, source: str = "parameters") -> Params:
        """Build from a mapping; unknown keys are an error naming ``source``."""
        names = {f.name for f in fields(cls)}
        if not isinstance(data, dict):
            raise InputError(f"{source}: parameters must be a table/object, got "
                             f"{bounded(data)}")
        unknown = sorted(str(k) for k in set(data) - names)
        if unknown:
            raise InputError(
                f"{source}: unknown parameter(s) {bounded(', '.join(unknown), 80)}; "
                f"known: {', '.join(sorted(names))}"
            )
        clean = dict(data)
        value = clean.get("max_bfs_checks")
        if isinstance(value, str) and value.lower() in ("none", "auto"):
            clean["max_bfs_checks"] = None if value.lower() == "none" else "auto"
        return cls(**clean)

    @classmethod
    def from_toml(cls, path: str | Path) -> Params:
        """Load from a TOML file: top-level keys, or a ``[params]`` table."""
        p = Path(path)
        data = loads_toml(read_text(p, what="parameter file"), source=str(p))
        if "params" in data and isinstance(data["params"], dict):
            data = data["params"]
        return cls.from_mapping(data, source=str(p))

    def replace(self, **changes: Any) -> Params:
        """A copy with some parameters changed (``None`` values are ignored)."""
        return replace(self, **{k: v for k, v in changes.items() if v is not None})

    def to_dict(self) -> dict[str, Any]:
        """Plain dictionary of all parameters."""
        return asdict(self)

    def to_toml(self) -> str:
        """The parameters as a TOML ``[params]`` table (an unbounded budget as ``"none"``)."""
        lines = ["[params]"]
        for k, v in self.to_dict().items():
            if v is None:
                v = "none"
            lines.append(f"{k} = {v!r}" if not isinstance(v, str) else f'{k} = "{v}"')
        return "\n".join(lines) + "\n"
