"""One verdict vocabulary (issue 20): holds / fails / not promised / inconclusive, their exit
codes, and the two cases users met: a loop cap reported as a failure, a map's geometry
reported as the algorithm failing."""

from __future__ import annotations

import json
import re
from pathlib import Path
from types import SimpleNamespace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from trisearch.cli.main import main
from trisearch.verdict import (
    EXIT_BAD_INPUT,
    Broken,
    Cut,
    Tally,
    Verdict,
    clip,
    exit_code,
    judge,
    worst,
)

ROOT = Path(__file__).resolve().parent.parent
TWO_ROOMS = ROOT / "examples" / "two_rooms.geojson"


def corridor(tmp_path: Path, length: int) -> Path:
    """A corridor one grid row wide, ``length`` m long, one start in the middle: a 1-robot S1
    search walks to one end, then random-walks back over visited vertices (many loops)."""
    doc = {"type": "FeatureCollection",
           "trisearch": {"name": f"corridor-{length}", "units": "m",
                         "grid": {"origin": [0.5, 0.6], "orientation_deg": 0}},
           "features": [
               {"type": "Feature", "properties": {"role": "area"},
                "geometry": {"type": "Polygon", "coordinates": [
                    [[0, 0], [length, 0], [length, 1.2], [0, 1.2], [0, 0]]]}},
               {"type": "Feature", "properties": {"role": "start"},
                "geometry": {"type": "Point", "coordinates": [length // 2 + 0.5, 0.6]}}]}
    path = tmp_path / f"corridor-{length}.geojson"
    path.write_text(json.dumps(doc))
    return path


# -- the vocabulary ----------------------------------------------------------------------------
def test_worst_orders_the_verdicts_and_exit_codes_follow() -> None:
    H, N, I, F = (Verdict.HOLDS, Verdict.NOT_PROMISED, Verdict.INCONCLUSIVE,  # noqa: E741
                  Verdict.FAILS)
    assert worst([]) is H and worst([H, N]) is N and worst([N, I, H]) is I
    assert worst([I, F, N]) is F
    assert [exit_code([v]) for v in (H, N, F, I)] == [0, 0, 1, 3]
    assert exit_code([N], strict=True) == 1 and exit_code([H], strict=True) == 0
    assert exit_code([I, N], strict=True) == 3 and EXIT_BAD_INPUT == 2


def test_judge_prefers_the_cut_then_the_broken_assumption_then_fails() -> None:
    cut = Cut(cap=100, bound=10_000, loops=100, visited=5, V_a=9)
    broken = [Broken("coverage", "every point of A_d within r_st of V_a", 0.03, 0, "m^2")]
    assert judge([]).verdict is Verdict.HOLDS
    assert judge([], cut=cut, broken=broken).verdict is Verdict.HOLDS
    assert judge(["x"], cut=cut, broken=broken).verdict is Verdict.INCONCLUSIVE
    np = judge(["x"], broken=broken)
    assert np.verdict is Verdict.NOT_PROMISED
    assert "coverage" in np.reason() and "measured 0.03 m^2, required 0 m^2" in np.reason()
    assert judge(["x"]).verdict is Verdict.FAILS and judge(["x"]).reason() == "x"


def test_cut_says_cap_bound_progress_and_the_next_cap() -> None:
    text = Cut(cap=60500, bound=87858100, loops=60500, visited=590, V_a=605, found=1,
               targets=2).text()
    for part in ("loop cap 60500", "after 60500 loops", "bound of 87858100", "590 of 605",
                 "1 of 2 target", "--max-loops 605000"):
        assert part in text, text
    assert Cut(cap=900, bound=1000, loops=900, visited=1, V_a=2).suggested_cap == 1000


def test_tally_keeps_the_worst_verdict_and_its_first_evidence() -> None:
    t = Tally()
    for o in (judge([]), judge(["a"], broken=[Broken("2.4", "w", 1.0, 2.0, "m")]),
              judge(["b"], broken=[Broken("2.4", "w", 1.5, 2.0, "m")]), judge([])):
        t.add(o)
    assert t.verdict is Verdict.NOT_PROMISED and t.counts[Verdict.HOLDS] == 2
    assert t.shown.messages == ("a",)


NUMBERISH = re.compile(r"[\w.+\-/^%·]")


@settings(max_examples=200, database=None)
@given(st.lists(st.one_of(st.floats(-1e6, 1e6, allow_nan=False).map(lambda x: f"{x:.6g}"),
                          st.sampled_from(["m^2", "at", "(", ")", ",", "region(s)", ";"])),
                min_size=1, max_size=30), st.integers(5, 80))
def test_clip_never_cuts_inside_a_number(words: list[str], width: int) -> None:
    text = " ".join(words)
    short = clip(text, width)
    if short == text:  # it fits, or is one word kept whole
        assert len(text) <= width or " " not in text
        return
    assert short.endswith(" …")
    kept = short[:-2]
    assert text.startswith(kept) and kept
    nxt = text[len(kept)]
    assert not (NUMBERISH.match(kept[-1]) and NUMBERISH.match(nxt)), (kept, text)
    assert len(kept) <= width or " " not in kept  # longer only to keep one word whole


# -- verify MAP: the two Done-when cases ------------------------------------------------------
def test_a_cap_below_the_bound_is_inconclusive_never_a_failure(tmp_path, capsys) -> None:
    """1-robot S1 on a corridor needs thousands of loops (it random-walks back along the
    visited half); cut at 1500 loops, far below the theorem's bound, completeness and
    absorption are *inconclusive* (exit 3): the cap, the bound, the progress and the cap to
    try next are printed; nothing 'fails' and no counterexample is written."""
    out = tmp_path / "out"
    args = ["verify", str(corridor(tmp_path, 200)), "--robots", "1", "--algorithms", "s1",
            "--situation", "2", "--starts", "map", "--examples", "3", "--max-loops", "1500",
            "--quiet", "--out", str(out)]
    assert main(args) == 3
    text = capsys.readouterr().out
    assert "FAILS" not in text and "verdict: inconclusive (exit 3)" in text
    line = re.search(r"INCONCLUSIVE\s+completeness.*\n(.*\n.*)", text)
    assert line, text
    reason = " ".join(line.group(1).split())
    assert "loop cap 1500 after 1500 loops" in reason and "bound of 9604000" in reason
    assert "of 200 vertices of V_a" in reason and "--max-loops 15000" in reason
    assert not (out / "counterexamples").exists()
    assert main([*args, "--json"]) == 3
    doc = json.loads(capsys.readouterr().out)
    props = {p["property"]: p for p in doc["properties"]}
    assert doc["verdict"] == "inconclusive" and doc["exit_status"] == 3
    for name in ("completeness", "absorption"):
        p = props[name]
        assert p["verdict"] == "inconclusive" and p["counterexample"] is None
        assert p["cut"]["cap"] == 1500 and p["cut"]["bound"] == 9604000
        assert p["cut"]["loops"] == 1500 and p["cut"]["visited"] < p["cut"]["V_a"] == 200
    assert props["collision-free-discrete"]["verdict"] == "holds"


def test_extend_cap_raises_the_cap_itself_and_then_the_search_holds(tmp_path, capsys) -> None:
    """--extend-cap K: a cut run is run again with 10x the cap (up to K times) before it is
    judged; on the corridor, 1500 -> 15000 -> 150000 loops is enough: every property holds."""
    args = ["verify", str(corridor(tmp_path, 200)), "--robots", "1", "--algorithms", "s1",
            "--situation", "2", "--starts", "map", "--examples", "2", "--max-loops", "1500",
            "--extend-cap", "2", "--quiet", "--json", "--out", str(tmp_path / "out")]
    assert main(args) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["verdict"] == "holds" and doc["cap_raised_in"] >= 1
    assert doc["loop_cap"] in (15000, 150000)
    bad = [a if a != "2" or args[k - 1] != "--extend-cap" else "7" for k, a in enumerate(args)]
    assert main(bad) == 2 and "--extend-cap must be in 0..6" in capsys.readouterr().err


def test_a_run_that_reaches_the_bound_without_ending_still_fails() -> None:
    """The cut is only a cut below the bound: a run capped at (or past) the theorem's bound
    that has not absorbed is a real failure of absorption."""
    from trisearch.verify.checks import absorption_bound
    from trisearch.verify.judge import cut_of

    run = SimpleNamespace(terminated=False, loops=50, max_loops=50, visited=3, V_a=4, robots=1,
                          situation=2, targets_found=[], targets_total=0)
    assert cut_of(run) is not None and cut_of(run).cap == 50
    run.max_loops = run.loops = absorption_bound(run)
    assert cut_of(run) is None
    run.terminated, run.loops, run.max_loops = True, 10, 50
    assert cut_of(run) is None


def test_a_map_whose_coverage_certificate_fails_is_not_promised(tmp_path, capsys) -> None:
    """two_rooms has square corners: after every vertex of V_a is visited, 0.03 m^2 of A_d is
    still farther than r_st from them (its coverage certificate fails, `check` says so).
    Completeness is then *not promised*, naming the certificate with measured and required;
    no counterexample is written; exit 0, and --strict makes it 1."""
    out = tmp_path / "out"
    args = ["verify", str(TWO_ROOMS), "--robots", "1-2", "--examples", "4", "--situation", "2",
            "--algorithms", "s3", "--quiet", "--out", str(out)]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "FAILS" not in text and "counterexample:" not in text
    assert re.search(r"NOT PROMISED\s+completeness", text), text
    flat = " ".join(text.split())
    assert "the map breaks coverage (every point of A_d within r_st of V_a): measured 0.03071 " \
           "m^2, required 0 m^2" in flat
    assert "what the run shows: coverage certificate fails: 0.03071 m^2" in flat
    assert not (out / "counterexamples").exists()
    assert main([*args, "--strict"]) == 1
    assert "verdict: not promised (exit 1; --strict" in capsys.readouterr().out
    assert main([*args, "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    comp = next(p for p in doc["properties"] if p["property"] == "completeness")
    assert comp["verdict"] == "not promised" and comp["counterexample"] is None
    assert [b["id"] for b in comp["not_promised_by"]] == ["coverage"]
    assert comp["not_promised_by"][0]["measured"] > 0 == comp["not_promised_by"][0]["required"]
    assert doc["verdict"] == "not promised" and doc["passed"]


def test_no_message_is_cut_inside_a_number(tmp_path, capsys) -> None:
    """The coverage detail is printed whole, wrapped at spaces (it once ended '(3.873, 7.77',
    cut mid-number)."""
    from trisearch.assumptions import check_coverage
    from trisearch.maps import load_map
    from trisearch.params import Params
    from trisearch.strategies import MapSpace

    space = MapSpace.of(load_map(TWO_ROOMS))
    detail = check_coverage(space.search_map, Params(), acc=space.acc).detail
    main(["verify", str(TWO_ROOMS), "--robots", "1", "--examples", "2", "--situation", "2",
          "--algorithms", "s3", "--quiet", "--out", str(tmp_path)])
    text = capsys.readouterr().out
    assert detail in " ".join(text.split())
    assert all(len(line) <= 100 or " " not in line.strip() for line in text.splitlines()
               if not line.lstrip().startswith(("worst", "trisearch replay")))


def test_verify_help_documents_every_exit_status(capsys) -> None:
    with pytest.raises(SystemExit):
        main(["verify", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for part in ("0 every property holds or is not promised", "1 a property fails",
                 "2 bad input", "3 inconclusive", "--strict"):
        assert part in text, part


def test_the_judge_of_the_plugin_warns_or_raises() -> None:
    """CaseJudge (the plugin's trisearch_judge): not promised is a warning, with strict an
    AssertionError naming the broken check; a failing property always raises."""
    from trisearch.maps import load_map
    from trisearch.strategies import MapSpace
    from trisearch.verdict import VerdictWarning
    from trisearch.verify.cases import Case
    from trisearch.verify.onmap import CaseJudge

    space = MapSpace.of(load_map(TWO_ROOMS))
    case = Case(space.search_map.with_(starts=space.search_map.starts[:1]), space.params, "s3",
                1, 2, 0)
    with pytest.warns(VerdictWarning, match="completeness not promised.*coverage"):
        outcomes = CaseJudge(space)(case)
    assert outcomes["completeness"].verdict is Verdict.NOT_PROMISED
    with pytest.raises(AssertionError, match="completeness not promised: the map breaks "
                                             "coverage"):
        CaseJudge(space, strict=True)(case)
    broken = Case(space.search_map.with_(starts=space.search_map.starts[:3]), space.params,
                  "s3-unordered", 3, 1, 0)
    judge_ = CaseJudge(space)
    outcomes = None
    for seed in range(30):  # the broken variant collides on some seed
        try:
            judge_(Case(broken.search_map, broken.params, broken.algorithm, 3, 1, seed))
        except AssertionError as exc:
            outcomes = str(exc)
            break
    assert outcomes and "fails" in outcomes


@pytest.mark.slow
@pytest.mark.timeout(1800)
def test_default_cap_on_a_long_corridor_is_inconclusive(tmp_path, capsys) -> None:
    """The Done-when case at the default cap (100 |V_a|): a 1-robot S1 search of a 1500 m
    corridor needs far more than 150 000 loops; verify says inconclusive (exit 3)."""
    args = ["verify", str(corridor(tmp_path, 1500)), "--robots", "1", "--algorithms", "s1",
            "--situation", "2", "--starts", "map", "--examples", "1", "--quiet", "--json",
            "--out", str(tmp_path / "out")]
    assert main(args) == 3
    doc = json.loads(capsys.readouterr().out)
    comp = next(p for p in doc["properties"] if p["property"] == "completeness")
    assert comp["verdict"] == "inconclusive" and comp["cut"]["cap"] == 150000
