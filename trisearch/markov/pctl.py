"""PCTL properties of the exact chain, checked by Storm, and the chain exported for others.

The chain of Theorem 3.1 goes to Storm with these **labels** (a state carries every label that
holds in it; Storm's PCTL parser and engine do the rest, e.g. ``P=? [F<=40 "done"]``):

===============  ==============================================================================
label            states
===============  ==============================================================================
``init``         the initial state
``absorbed``     absorbing states (the search stopped: a stop rule, or a stop the engine reports)
``done``         absorbing states in which every target is detected (situation I, eq. (2)) or
                 the explored map is complete (situation II, eq. (3)): Theorem 3.1's success
``trap``         states from which no absorbing state is reachable (a closed class that never
                 absorbs); ``P=? [F "trap"]`` is 0 exactly when the theorem holds on the chain
``collision``    two robots on one vertex (the discrete collision of §3.1 step 4: unreachable
                 in every chain of S1-S3; ``P=? [F "collision"]`` must be 0)
``found_T``      target T was detected before the state's loop, or the search stopped in the
                 state with every target detected (eq. (2)); situation I only (situation II
                 states do not hold the known targets, markov/states.py), e.g. ``found_0``
===============  ==============================================================================

and the **rewards** ``loops`` (1 on every non-absorbing state: ``R{"loops"}=? [F "absorbed"]``
is the expected number of loops) and ``seconds`` (the expected length of the state's loop,
t_c + the slowest robot's rotation and translation, §3.3: ``R{"seconds"}=? [F "absorbed"]`` is
the expected search time in seconds, ``RunResult.search_time``).  ``seconds`` needs a chain
built with ``seconds=True``: a loop's length depends on the robots' headings, which the states
then hold (markov/states.py); :func:`rewards` lists what a chain offers.

:func:`write_explicit` writes the same chain, labels and rewards in the explicit formats of
Storm (``.tra``/``.lab``/``.rew``, read back by ``stormpy.build_model_from_explicit``) and of
PRISM (``.tra``/``.sta``/``.lab``/``.srew``, for ``prism -importmodel``; ``seconds`` in
``.seconds.rew``/``.seconds.srew``), so that a PRISM or Storm user can check properties of
their own.
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from trisearch.errors import InputError
from trisearch.markov.analysis import reachability
from trisearch.markov.chain import SUCCESS, MarkovChain

__all__ = ["PropertyValue", "check_properties", "parse_properties", "property_bound", "rewards",
           "state_labels", "to_labelled_drn", "wants_seconds", "write_explicit"]

#: the most properties one call checks (each is one Storm run)
MAX_PROPERTIES = 100


def state_labels(chain: MarkovChain) -> dict[str, np.ndarray]:
    """Every label of the module docstring -> boolean mask over the states."""
    n = chain.n_states
    absorbing = chain.absorbing
    init = np.zeros(n, dtype=bool)
    init[0] = True
    labels = {"init": init, "absorbed": absorbing,
              "done": np.array([s in SUCCESS for s in chain.stop], dtype=bool)}
    if chain.cut is None:
        labels["trap"] = ~reachability(chain)
    else:  # "trap" is a property of the whole chain: undecided in a chain cut at a horizon
        labels["horizon"] = chain.cut
    fast = getattr(chain.states, "positions_and_found", None)  # compiled explorer's states
    if fast is not None:
        positions, found = fast()
    else:
        positions = [[robot[0] for robot in key[0]] for key in chain.states]
        found = [key[1] for key in chain.states] if chain.situation == 1 else []
    labels["collision"] = np.array([len(set(p)) < len(p) for p in positions], dtype=bool)
    if chain.situation == 1:
        every = [stop == "targets" for stop in chain.stop]
        for t in range(int(chain.info.get("targets", 0))):
            labels[f"found_{t}"] = np.array([t in f or e for f, e in zip(found, every,
                                                                         strict=True)])
    return labels


def rewards(chain: MarkovChain) -> dict[str, np.ndarray]:
    """Every reward the chain offers -> its value per state (module docstring)."""
    steps = ~chain.absorbing if chain.cut is None else ~chain.absorbing & ~chain.cut
    out = {"loops": steps.astype(float)}
    if chain.loop_seconds is not None:
        out["seconds"] = np.asarray(chain.loop_seconds, dtype=float)
    return out


def wants_seconds(formulas: Sequence[str]) -> bool:
    """Whether a property names the ``seconds`` reward (its chain needs the headings)."""
    return any(isinstance(f, str) and '{"seconds"}' in f.replace(" ", "") for f in formulas)


_WORD = re.compile(r"(?<![\w.])[A-Za-z_]\w*")
_BOUND = re.compile(r"\s*(?:<=\s*(\d+)(?![\w.])|<\s*(\d+)(?![\w.])"
                    r"|\[\s*\d+\s*,\s*(\d+)\s*\])")
_STATE_WORDS = {"P", "R", "Pmin", "Pmax", "Rmin", "Rmax", "true", "false", "min", "max"}


def property_bound(formula: str) -> int | None:
    """How many loops decide ``formula``: the sum of its path operators' step bounds (F<=k,
    F<k, F[a,b], U<=k, C<=k count k or b, X counts 1, I=k counts k), or None when some
    operator is unbounded (F, G, U, LRA, S, ...; Storm has no bounded G) or a word is
    unknown: then only the whole chain decides it.  The sum bounds the nesting depth, so a
    chain cut at this horizon gives the formula's exact value (MarkovChain.horizon)."""
    if not isinstance(formula, str):
        return None
    text = re.sub(r'"[^"]*"', " ", formula)
    total = 0
    for m in _WORD.finditer(text):
        word = m.group(0)
        if word in _STATE_WORDS:
            continue
        rest = text[m.end():]
        if word == "X":
            total += 1
            continue
        if word == "I":
            eq = re.match(r"\s*=\s*(\d+)", rest)
            if eq is None:
                return None
            total += int(eq.group(1))
            continue
        b = _BOUND.match(rest) if word in ("F", "U", "C") else None
        if b is None:
            return None
        total += int(next(g for g in b.groups() if g is not None))
    return total


def to_labelled_drn(chain: MarkovChain) -> str:
    """The chain in Storm's DRN format with every label and every reward (:func:`rewards`)."""
    labels = state_labels(chain)
    names = list(labels)
    rew = rewards(chain)
    lines = [f"// trisearch: Theorem 3.1 chain, {chain.algorithm} situation {chain.situation}, "
             f"{chain.robots} robot(s)", "@type: DTMC", "@parameters", "", "@reward_models",
             " ".join(rew), "@nr_states", str(chain.n_states), "@nr_choices",
             str(chain.n_states), "@model"]
    columns = list(rew.values())
    for s in range(chain.n_states):
        held = " ".join(name for name in names if labels[name][s])
        values = ", ".join(_num(float(c[s])) for c in columns)
        lines.append(f"state {s} [{values}] {held}".rstrip())
        lines.append("\taction 0")
        d = int(chain.denom[s])
        for k in range(int(chain.indptr[s]), int(chain.indptr[s + 1])):
            num = int(chain.numer[k])
            lines.append(f"\t\t{int(chain.indices[k])} : {'1' if num == d else f'{num}/{d}'}")
    return "\n".join(lines) + "\n"


def _num(x: float) -> str:
    """A reward as DRN text: integers bare, others as the shortest exact decimal."""
    return str(int(x)) if x.is_integer() else repr(x)


@dataclass(frozen=True)
class PropertyValue:
    """Storm's value of one property in the initial state."""

    formula: str
    value: float | bool
    bounds: tuple[float, float] | None = None

    def to_dict(self) -> dict[str, object]:
        v = self.value
        shown: object = v if isinstance(v, bool) or np.isfinite(v) else "inf"
        return {"property": self.formula, "value": shown,
                "bounds": list(self.bounds) if self.bounds else None}


def parse_properties(formulas: Sequence[str]) -> None:
    """Storm's parser on each formula before a chain is built (labels are checked later,
    against the chain): an unparsable one is an :class:`InputError` at once."""
    from trisearch.markov.storm import import_stormpy

    if len(formulas) > MAX_PROPERTIES:
        raise InputError(f"--property: at most {MAX_PROPERTIES} properties, got {len(formulas)}")
    if formulas:
        stormpy = import_stormpy()
        for formula in formulas:
            _parse(stormpy, formula, "init, absorbed, done, trap, horizon, collision, found_T")


def check_properties(chain: MarkovChain, formulas: Sequence[str], *,
                     precision: float = 1e-10) -> list[PropertyValue]:
    """Check each PCTL ``formula`` (Storm's syntax) on ``chain`` with Storm's own parser and
    engine; an unparsable formula or an unknown label raises :class:`InputError`."""
    from trisearch.markov.storm import build_drn_model, import_stormpy

    if len(formulas) > MAX_PROPERTIES:
        raise InputError(f"--property: at most {MAX_PROPERTIES} properties, got {len(formulas)}")
    stormpy = import_stormpy()
    import stormpy.environments as envs

    labels = state_labels(chain)
    offered = list(rewards(chain))
    model = build_drn_model(to_labelled_drn(chain))
    for name in labels:  # DRN names only the labels some state carries ("collision": none)
        if not model.labeling.contains_label(name):
            model.labeling.add_label(name)
    env = envs.sound()
    env.solver().native().precision = stormpy.Rational(f"{precision!r}")
    init = int(next(iter(model.initial_states)))
    known = ", ".join(labels)
    out = []
    for formula in formulas:
        prop = _parse(stormpy, _resolve_labels(formula, labels, offered), known)
        try:
            with _quiet_stderr():  # Storm logs why it refuses on fd 2 itself
                res = stormpy.model_checking(model, prop, environment=env)
        except (RuntimeError, TypeError) as exc:  # TypeError: multi(...) is not for a DTMC
            raise InputError(f"--property {_shown(formula)}: Storm cannot check it: "
                             f"{_shown(str(exc).splitlines()[0] if str(exc) else '', 200)}"
                             ) from None
        if res is None:  # e.g. a reward bounded F<=k or a quantile: Storm answers nothing
            raise InputError(f"--property {_shown(formula)}: Storm gives no value for it "
                             f"on this chain (its DTMC engine does not support this form)")
        out.append(_value(res, init, formula))
    return out


_QUOTED = re.compile(r'(\{?)"([^"]*)"')


def _resolve_labels(formula: str, labels: dict[str, np.ndarray],
                    offered: Sequence[str] = ("loops",)) -> str:
    """The formula with every label checked against ours (an unknown one is an error naming
    them) and the reward name checked."""
    if not isinstance(formula, str):
        raise InputError(f"--property: expected a PCTL formula, got {_shown(formula)}")

    def sub(m: re.Match[str]) -> str:
        brace, name = m.group(1), m.group(2)
        if brace:
            if name == "seconds" and name not in offered:
                raise InputError(f"--property {_shown(formula)}: the reward \"seconds\" needs "
                                 f"a chain built with its headings (seconds=True)")
            if name not in offered:
                raise InputError(f"--property {_shown(formula)}: unknown reward {name!r:.40}; "
                                 f"the rewards are \"loops\" and \"seconds\"")
            return m.group(0)
        if name == "trap" and "horizon" in labels:
            raise InputError(f"--property {_shown(formula)}: the label \"trap\" needs the "
                             f"whole chain, and this one is cut at a horizon (--horizon none)")
        if name not in labels:
            raise InputError(f"--property {_shown(formula)}: unknown label {name!r:.40}; "
                             f"labels: {', '.join(labels)}")
        return m.group(0)

    return _QUOTED.sub(sub, formula)


def _parse(stormpy, formula: str, known: str):  # type: ignore[no-untyped-def]
    if not isinstance(formula, str) or not formula.strip() or len(formula) > 2000:
        raise InputError(f"--property: expected a PCTL formula such as 'P=? [F<=40 \"done\"]', "
                         f"got {_shown(formula)}")
    try:
        with _quiet_stderr():  # Storm logs its parse errors on fd 2 itself
            props = stormpy.parse_properties(formula)
    except RuntimeError as exc:
        lines = [x.strip() for x in str(exc).splitlines() if x.strip()]
        why = next((x for x in lines if "error" in x.lower()), lines[0] if lines else "")
        raise InputError(f"--property {_shown(formula)}: Storm cannot parse it "
                         f"({_shown(why or 'no reason given', 160)}); "
                         f"labels: {known}; rewards: loops, seconds") from None
    if len(props) != 1:
        raise InputError(f"--property {_shown(formula)}: give one formula per --property")
    return props[0]


@contextlib.contextmanager
def _quiet_stderr() -> Iterator[None]:
    """File descriptors 1 and 2 sent to /dev/null meanwhile (Storm's C++ logger writes its
    parse errors there itself; stdout may be a --json document)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            os.dup2(null.fileno(), 2)
            yield
    finally:
        for fd, copy in zip((1, 2), saved, strict=True):
            os.dup2(copy, fd)
            os.close(copy)


def _value(res, init: int, formula: str) -> PropertyValue:  # type: ignore[no-untyped-def]
    qualitative = res.is_qualitative
    if qualitative() if callable(qualitative) else qualitative:
        return PropertyValue(formula, bool(res.get_truth_values_vector()[init]))
    v = res.get_value(init)
    bounds = None
    if hasattr(res, "has_lower_bounds") and res.has_lower_bounds() and res.has_upper_bounds():
        bounds = (float(res.get_lower_bound(init)), float(res.get_upper_bound(init)))
    return PropertyValue(formula, float(v), bounds)


def _shown(v: object, n: int = 60) -> str:
    s = repr(v) if not isinstance(v, str) else v
    return s if len(s) <= n else s[:n] + "..."


# -- export ------------------------------------------------------------------------------------
def write_explicit(chain: MarkovChain, prefix: str | Path, *, dialect: str = "storm"
                   ) -> list[Path]:
    """Write the chain in Storm's (``dialect="storm"``: PREFIX.tra, .lab, .rew) or PRISM's
    (``"prism"``: PREFIX.tra, .sta, .lab, .srew) explicit format; returns the paths written.
    The state reward files hold ``loops``; a chain with ``loop_seconds`` also gets the reward
    ``seconds`` in PREFIX.seconds.rew (Storm) or PREFIX.seconds.srew (PRISM), one reward
    structure per file (load it as the state rewards).  Probabilities and rewards are written
    as the shortest decimals that read back as the same doubles."""
    if dialect not in ("storm", "prism"):
        raise InputError(f"--export-format must be storm or prism, got {_shown(dialect)}")
    from trisearch.io import atomic_write

    labels = state_labels(chain)
    files = (_storm_files if dialect == "storm" else _prism_files)(chain, labels)
    prefix = Path(prefix)
    written = []
    for suffix, text in files.items():
        path = prefix.with_name(prefix.name + suffix)
        atomic_write(path, text, flag="--export")
        written.append(path)
    return written


def _rows(chain: MarkovChain) -> list[str]:
    p = chain.probabilities
    return [f"{s} {int(chain.indices[k])} {float(p[k])!r}" for s in range(chain.n_states)
            for k in range(int(chain.indptr[s]), int(chain.indptr[s + 1]))]


def _reward_lines(chain: MarkovChain) -> dict[str, list[str]]:
    """Every reward (:func:`rewards`) -> its ``state value`` lines (non-zero values only)."""
    return {name: [f"{s} {_num(float(x))}" for s, x in enumerate(values.tolist()) if x != 0]
            for name, values in rewards(chain).items()}


def _storm_files(chain: MarkovChain, labels: dict[str, np.ndarray]) -> dict[str, str]:
    lab = ["#DECLARATION", " ".join(labels), "#END"]
    for s in range(chain.n_states):
        held = [name for name in labels if labels[name][s]]
        if held:
            lab.append(f"{s} {' '.join(held)}")
    out = {".tra": "\n".join(["dtmc", *_rows(chain)]) + "\n", ".lab": "\n".join(lab) + "\n"}
    for name, lines in _reward_lines(chain).items():
        out[".rew" if name == "loops" else f".{name}.rew"] = "\n".join(lines) + "\n"
    return out


def _prism_files(chain: MarkovChain, labels: dict[str, np.ndarray]) -> dict[str, str]:
    names = list(labels)
    lab = [" ".join(f'{i}="{name}"' for i, name in enumerate(names))]
    for s in range(chain.n_states):
        held = [str(i) for i, name in enumerate(names) if labels[name][s]]
        if held:
            lab.append(f"{s}: {' '.join(held)}")
    out = {".tra": "\n".join([f"{chain.n_states} {chain.n_transitions}", *_rows(chain)]) + "\n",
           ".sta": "\n".join(["(s)", *(f"{s}:({s})" for s in range(chain.n_states))]) + "\n",
           ".lab": "\n".join(lab) + "\n"}
    for name, lines in _reward_lines(chain).items():
        out[".srew" if name == "loops" else f".{name}.srew"] = "\n".join(
            [f"{chain.n_states} {len(lines)}", *lines]) + "\n"
    return out
