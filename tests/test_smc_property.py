"""The property language of ``trisearch smc``: markov --property's syntax and labels, and every
formula it accepts means the same in Storm (issue 24).

spec: SMC.property
"""

from __future__ import annotations

import pytest

from trisearch.errors import InputError
from trisearch.smc.property import parse_property

pytestmark = pytest.mark.spec("SMC.property")

ACCEPTED = [
    'P>=0.9 [F<=600 "done"]', 'P<0.3 [F<=4 "done"]', 'P>0.2 [F "done"]',
    'P<=0.6 [F{"loops"}<=4 "done"]', 'P=? [F<=4 "done"]', 'P=? [F "done"]',
    'P<=0.01 [F<=5 "collision"]', 'P<0.5 [F "collision"]', 'P>=0.99 [G<=5 !"collision"]',
    'P>=0.99 [G !"collision"]', 'P=? [G<=3 !"collision"]', '  P >= 0.5 [ F <= 4 "done" ] ',
]
SECONDS = ['P>=0.9 [F{"seconds"}<=30 "done"]', 'P=? [F{"seconds"}<=12.5 "done"]']

REFUSED = {
    'P>=1.5 [F<=4 "done"]': "strictly between 0 and 1",
    'P>=0 [F<=4 "done"]': "strictly between 0 and 1",
    'P=? [F<=4 "trap"]': "exact chain only",
    'P=? [F<=4 "found_0"]': "exact chain only",
    'P=? [F<=4 "nope"]': "is not a label",
    'P=? [F<=3.5 "done"]': "whole number",
    'P=? [F<=0 "done"]': "whole number",
    'P=? [F !"done"]': "not its negation",
    'P=? [G<=3 "collision"]': "G is for safety",
    'P=? [F{"seconds"}<=5 "collision"]': "seconds is for \"done\" only",
    'P=? [F{"seconds"} "done"]': "expected F",
    'P=? [F{"energy"}<=5 "done"]': "unknown bound",
    'R=? [F "absorbed"]': "expected P>=p",
    'P=? [F<=4 "done"] & P=? [F "done"]': "expected",
    "": "expected a formula",
}


@pytest.mark.parametrize("text", ACCEPTED + SECONDS)
def test_accepted_formulas_parse(text: str) -> None:
    p = parse_property(text)
    assert p.text == text.strip() and p.label in ("done", "collision")


@pytest.mark.parametrize(("text", "why"), sorted(REFUSED.items()))
def test_refused_formulas_are_one_line_errors_naming_the_flag(text: str, why: str) -> None:
    with pytest.raises(InputError) as exc:
        parse_property(text)
    msg = str(exc.value)
    assert msg.startswith("--property") and why in msg and "\n" not in msg


def test_the_path_event_of_a_run() -> None:
    done = parse_property('P>=0.5 [F<=4 "done"]')
    assert done.cap == 4 and done.event(4, 9.0, True, 0) and not done.event(4, 9.0, False, 0)
    assert not done.event(5, 9.0, True, 0)  # (a run capped at 4 never shows 5 loops)
    secs = parse_property('P>=0.5 [F{"seconds"}<=9 "done"]')
    assert secs.cap is None and secs.event(400, 9.0, True, 0) and not secs.event(1, 9.5, True, 0)
    safe = parse_property('P>=0.5 [G<=7 !"collision"]')
    assert safe.cap == 7 and safe.event(7, 1.0, False, 0) and not safe.event(3, 1.0, True, 2)
    assert parse_property('P<0.5 [F "collision"]').event(3, 1.0, True, 1)


@pytest.fixture(scope="module")
def path4():  # type: ignore[no-untyped-def]
    """Path 0-1-2-3, one robot, situation II: T = 4 or 5 loops, each with probability 1/2."""
    from trisearch.kernel import KernelWorld
    from trisearch.markov import build_chain
    from trisearch.markov.examples import example

    m, p = example("path-4")
    return KernelWorld.build(m, p, robots=1), build_chain(m, p, robots=1, algorithm="s3",
                                                          situation=2)


@pytest.mark.parametrize("text", ACCEPTED)
def test_every_formula_means_the_same_in_storm(text: str, path4) -> None:  # type: ignore
    """Storm (through markov/pctl.py) accepts the formula's Storm form; its exact value of
    the path event equals the frequency of the event over 400 runs of the kernel, up to the
    99.9 % Clopper-Pearson interval; a P>=p / P<p verdict of Storm is the one the exact
    probability gives."""
    pytest.importorskip("stormpy")
    from trisearch.kernel import simulate_kernel
    from trisearch.markov.pctl import check_properties
    from trisearch.smc.stats import clopper_pearson

    kworld, chain = path4
    prop = parse_property(text)
    formula, complement = prop.storm()
    estimate_form = "P=? [" + formula.split("[", 1)[1]
    [exact] = check_properties(chain, [estimate_form])
    value = 1.0 - exact.value if complement else exact.value
    if not prop.quantitative:
        [verdict] = check_properties(chain, [formula])
        t = float(prop.threshold)  # type: ignore[arg-type]
        assert verdict.value == {">=": value >= t, ">": value > t, "<=": value <= t,
                                 "<": value < t}[prop.op]
    runs = [simulate_kernel(None, kworld=kworld, robots=1, situation=2, seed=s, max_loops=prop.cap)
            for s in range(400)]
    hits = sum(prop.event(r.loops, r.search_time, r.terminated, r.collisions["total"])
               for r in runs)
    lo, hi = clopper_pearson(hits, 400, 0.999)
    assert lo - 1e-12 <= value <= hi + 1e-12, (text, value, hits)


@pytest.mark.parametrize("text", SECONDS)
def test_seconds_bounds_parse_in_storm_but_the_chain_has_no_seconds_reward(text: str,
                                                                           path4) -> None:  # type: ignore
    """Storm's parser reads F{"seconds"}<=T (a reward bound); a chain built without headings
    offers only the ``loops`` reward (a loop's length depends on headings its states do not
    hold), so ``check_properties`` on it refuses the formula in one line (``markov
    --property`` builds a chain with headings for it)."""
    stormpy = pytest.importorskip("stormpy")
    from trisearch.markov.pctl import _quiet_stderr, check_properties

    formula, _ = parse_property(text).storm()
    with _quiet_stderr():
        assert len(stormpy.parse_properties(formula)) == 1
    with pytest.raises(InputError,
                       match="the reward \"seconds\" needs a chain built with its headings"):
        check_properties(path4[1], [formula])
