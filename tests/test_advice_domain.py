"""Advice inside the parameter domain (issue 20): every ``to change`` and ``--suggest`` value
of every built-in and example map respects a > 0, r_safe >= r_rob + e, and names the other
checks (M.1, 2.6) it would break; a ``--suggest`` result passes ``check``."""

from __future__ import annotations

import math
import re
import shlex
from pathlib import Path

import pytest

from trisearch.assumptions import check_all
from trisearch.assumptions.domain import advise
from trisearch.assumptions.suggest import suggest
from trisearch.cli.main import main
from trisearch.maps import load_builtin, load_map
from trisearch.maps.builtin import BUILTIN_MAPS
from trisearch.params import Params

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE_MAPS = ("examples/two_rooms.geojson", "examples/small_warehouse.yaml")
TB3 = ROOT / "examples" / "tb3_burger.toml"
PARAMS = {"paper": Params(), "tb3": Params.from_toml(TB3)}

#: A bound on a parameter in advice text: name, relation, value in metres.
BOUND = re.compile(r"\b(a|r_safe|r_st|r_so|r_c|r_rob)\s*(<=|>=|<|>)\s*(-?\d+(?:\.\d+)?(?:e-?\d+)?)"
                   r"\s*m\b")


def _maps() -> list[tuple[str, object]]:
    return ([(f"builtin:{n}", load_builtin(n)) for n in sorted(BUILTIN_MAPS)]
            + [(p, load_map(ROOT / p)) for p in EXAMPLE_MAPS])


@pytest.fixture(scope="module")
def advice() -> list[tuple[str, str, Params, str]]:
    """(map, params label, params, text) for every to-change and suggest text."""
    out = []
    for name, m in _maps():
        for label, p in PARAMS.items():
            for r in check_all(m, p):
                if r.to_change:
                    out.append((name, f"{label} {r.id}", p, r.to_change))
            s = suggest(m, p)
            out.append((name, f"{label} suggest", p, s.text()))
    return out


def _offered(text: str) -> list[tuple[str, str, float, str]]:
    """The bounds a text offers (not those it says would be needed and cannot be), each with
    the clause around it."""
    found = []
    for m in BOUND.finditer(text):
        before = text[max(0, m.start() - 16):m.start()]
        if "would need" in before or "needs" in before[-7:] and "but" in text[
                max(0, m.start() - 30):m.start()]:
            continue  # "it would need r_safe < 0.25 m, but ...", "but M.1 needs a >= ..."
        clause = text[m.start():m.start() + 200]
        found.append((m.group(1), m.group(2), float(m.group(3)), clause))
    return found


def test_every_advice_respects_the_parameters_own_domain(advice) -> None:
    seen = 0
    for name, label, p, text in advice:
        for param, rel, value, clause in _offered(text):
            seen += 1
            where = f"{name} [{label}]: {text}"
            if rel in ("<", "<="):
                assert value > 0, where  # a > 0, and every range is a length
                if param == "r_safe":
                    assert value > p.r_rob + p.e or (rel == "<=" and
                                                     value >= p.r_rob + p.e), where
            if param == "a" and rel in ("<", "<=") and value < 4 / math.sqrt(3) * p.r_rob:
                assert "M.1" in clause, where  # advice that breaks M.1 says so
            if param == "r_st" and rel in ("<", "<=") and value < p.a + p.r_safe - 1e-9:
                assert "2.6" in text, where
    assert seen >= 20  # the maps do give advice: the test sees it


def test_the_advice_that_users_met_is_gone(advice) -> None:
    texts = " ".join(t for *_, t in advice)
    assert "r_safe < -" not in texts and "a <= -" not in texts and "a < -" not in texts
    assert not re.search(r"[^d] r_safe < 0\.1275", texts)


def test_no_suggestion_names_the_checks_that_conflict_and_by_how_much() -> None:
    s = suggest(load_builtin("tb3-sandbox"), Params())
    assert s.a is None
    assert "2.4 needs a < 0.1 m, but M.1 needs a >= 4/sqrt(3) r_rob = 0.5774 m" in s.why_none
    assert "conflict, by 0.4774 m" in s.why_none


def test_advise_keeps_a_bound_inside_the_domain_or_says_why_not() -> None:
    p = Params()
    assert advise("a", "<", 2.0, p) == "a < 2 m"
    assert advise("a", "<=", -0.1, p) == "no a helps (it would need a <= 0 m or less)"
    assert "Def. 2.2 needs r_safe >= r_rob + e = 0.3 m" in advise("r_safe", "<", 0.3, p)
    assert advise("r_safe", "<", 0.31, p) == "r_safe < 0.31 m"
    assert "2.6 needs r_st >= a + r_safe = 1.3 m" in advise("r_st", "<=", 1.0, p)
    assert "2.7 needs a <= 1 m" in advise("a", ">=", 1.5, p)


@pytest.mark.parametrize("map_args,config", [
    (["--builtin", "corridor"], []),
    (["--builtin", "tb3-sandbox"], ["--config", str(TB3)]),
])
def test_check_with_a_suggest_result_holds(map_args, config, capsys) -> None:
    """The suggestion's own flags (``check it: ...``, and ``flags`` in --json), given to
    ``check``, make every check hold (exit 0)."""
    import json

    assert main(["check", *map_args, *config, "--suggest", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["all_hold"] and doc["flags"]
    assert main(["check", *map_args, *config, *shlex.split(doc["flags"])]) == 0, \
        capsys.readouterr().out
    out = capsys.readouterr().out
    assert "10/10 hold" in out


@pytest.mark.parametrize("name", ["builtin:tb3-sandbox", "examples/two_rooms.geojson"])
def test_the_early_exit_2_8_test_of_the_bisection_is_the_full_one(name) -> None:
    """max_r_st_2_8's probe (_fails: cached rings, radius profiles kept per scale across the
    r_st tried, stops at the first failing ring) answers exactly as the full measurement
    (_measure's failing places) at every r_st."""
    import numpy as np

    from trisearch.assumptions.curvature import _Convex, _fails, _measure
    from trisearch.assumptions.geometry import free_space

    m = load_builtin(name.split(":")[1]) if name.startswith("builtin:") else load_map(ROOT / name)
    fs, res = free_space(m), m.raster_resolution
    convex, first = _Convex(fs, res), []
    answers = []
    for r in np.geomspace(0.05, 2.0, 10):
        p = Params().replace(r_st=float(r))
        full = bool(_measure(fs, p, res)[2])
        assert _fails(convex, p, first) == full, r
        answers.append(full)
    assert True in answers and (False in answers or name.endswith("two_rooms.geojson"))
    if res is not None:  # below 16 pixels the scale stays: profiles are reused, not re-read
        assert len(convex._profiles) < len(convex.lines) * 10
