"""``trisearch verify MAP``, the ``runs_on`` strategy and the pytest plugin."""

from __future__ import annotations

import hashlib
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis.errors import InvalidArgument

from trisearch.assumptions.initial import check_2_2
from trisearch.cli.main import main
from trisearch.maps import load_builtin, load_map
from trisearch.params import Params
from trisearch.strategies import MapSpace, runs_on
from trisearch.verify.cases import Case, run_case, stall_length

ROOT = Path(__file__).resolve().parent.parent
TWO_ROOMS = ROOT / "examples" / "two_rooms.geojson"
SPACE = MapSpace.of(load_map(TWO_ROOMS))


@settings(max_examples=15, database=None)
@given(runs_on(SPACE, robots=(1, 6), starts="random", targets="random", n_targets=(0, 3)))
def test_drawn_starts_are_admissible_and_targets_detectable(case: Case) -> None:
    """Ass. 2.2 as the checker measures it holds for every drawn start set; every drawn
    target is within r_st of a vertex of V_a (so it can be detected)."""
    res = check_2_2(case.search_map, case.params)
    assert res.holds, res.detail
    assert len(case.search_map.starts) == case.robots
    r_st = case.params.r_st
    for tx, ty in case.search_map.targets:
        assert min(math.hypot(tx - x, ty - y) for x, y in
                   (SPACE.acc.grid.point(v) for v in SPACE.vertices)) <= r_st


@settings(max_examples=3, database=None)
@given(runs_on(load_builtin("paper-fig1"), robots=(3, 3)))
def test_map_starts_are_used_in_auto_mode(case: Case) -> None:
    assert case.search_map.starts == load_builtin("paper-fig1").starts[:3]
    assert case.search_map.targets == load_builtin("paper-fig1").targets


INVALID = [{"robots": 0}, {"robots": (3, 1)}, {"algorithms": "s9"}, {"situations": 3},
           {"starts": "dock"}, {"targets": "x"}, {"n_targets": (-1, 1)},
           {"robots": (200, 200), "starts": "random"},
           {"robots": (len(SPACE.search_map.starts) + 1, 9), "starts": "map"}]


@pytest.mark.parametrize("kwargs", INVALID)
def test_runs_on_invalid_arguments_raise_eagerly(kwargs: dict) -> None:
    with pytest.raises(InvalidArgument):
        runs_on(SPACE, **kwargs)


def test_stall_length_counts_loops_without_a_new_vertex() -> None:
    class R:  # the only field stall_length reads
        paths = [[(0, 0), (1, 0), (0, 0), (1, 0), (2, 0), (2, 0)],
                 [(5, 5), (5, 5), (5, 5), (5, 5), (5, 5), (5, 5)]]

    assert stall_length(R()) == 2  # loops 2 and 3 revisit; loop 4 reaches (2, 0)
    R.paths = [[(0, 0), (1, 0)]]
    assert stall_length(R()) == 0


def test_verify_builtin_map_prints_one_line_per_property(tmp_path, capsys) -> None:
    code = main(["verify", "--builtin", "paper-fig1", "--robots", "1-3", "--examples", "3",
                 "--algorithms", "s3", "--quiet", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0, out
    for prop in ("completeness", "collision-free-discrete", "collision-free-continuous",
                 "absorption"):
        assert sum(line.split()[1:2] == [prop] for line in out.splitlines()) == 1, out
    worst = sorted((tmp_path / "worst").iterdir())
    assert worst and all((d / "trace.jsonl").is_file() for d in worst)
    assert main(["replay", str(worst[0])]) == 0  # worst cases replay, and the property holds


def test_verify_failure_writes_a_counterexample_that_replays(tmp_path, capsys) -> None:
    """s3-unordered is broken on purpose (robots choose without seeing earlier choices): on
    paper-fig1, which meets 2.7 and M.1, two robots end on one vertex; that *fails*, and the
    shrunk case is written as a counterexample that replays and still fails."""
    code = main(["verify", "--builtin", "paper-fig1", "--robots", "2-4", "--examples", "20",
                 "--situation", "1", "--algorithms", "s3-unordered", "--quiet", "--json",
                 "--out", str(tmp_path)])
    doc = json.loads(capsys.readouterr().out)
    assert code == 1 and not doc["passed"] and doc["verdict"] == "fails"
    failing = [p for p in doc["properties"] if p["verdict"] == "fails"]
    assert "collision-free-discrete" in [p["property"] for p in failing]
    ce = Path(failing[0]["counterexample"])
    assert ce.parent == tmp_path / "counterexamples"
    assert {"README.md", "map.geojson", "params.toml", "picture.png", "run.json",
            "trace.jsonl"} <= {p.name for p in ce.iterdir()}
    assert main(["replay", str(ce)]) == 1  # reproduces, and still fails


@pytest.mark.parametrize("args,message", [
    (["--robots", "0"], "--robots"), (["--robots", "a-b"], "--robots"),
    (["--robots", "1-2-3"], "--robots"), (["--algorithms", "s9"], "--algorithms"),
    (["--examples", "0"], "--examples"), (["--seed", "-1"], "--seed"),
    (["--robots", "2000", "--starts", "random"], "only 866 vertices"),
])
def test_verify_bad_input_exit_2(args, message, tmp_path, capsys) -> None:
    code = main(["verify", "--builtin", "paper-fig1", "--out", str(tmp_path), *args])
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err


def test_suite_record_does_not_touch_the_committed_one(tmp_path, monkeypatch) -> None:
    committed = ROOT / "reports" / "verification.json"
    before = hashlib.sha256(committed.read_bytes()).hexdigest()
    monkeypatch.chdir(tmp_path)
    record = tmp_path / "rec.json"
    import os

    keys = ("TRISEARCH_VERIFY_JSON", "HYPOTHESIS_PROFILE", "TRISEARCH_KEEP_COUNTEREXAMPLES",
            "TRISEARCH_VERIFY_COMMAND")
    before_env = {k: os.environ.get(k) for k in keys}
    code = main(["verify", "--suite", str(ROOT / "properties"), "-k",
                 "test_continuous_separation_is_reported_as_a_number", "--record", str(record)])
    assert code == 0
    # nothing leaks into this session (a leaked KEEP_COUNTEREXAMPLES made later tests
    # replace the committed counterexample)
    assert {k: os.environ.get(k) for k in keys} == before_env
    doc = json.loads(record.read_text())
    assert [t["outcome"] for t in doc["tests"]] == ["passed"]
    assert hashlib.sha256(committed.read_bytes()).hexdigest() == before
    from trisearch.cli.main import build_parser

    args = build_parser().parse_args(["verify"])
    assert args.record == Path("verify-out/verification.json")


def test_engine_knob_refuses_a_missing_kernel(monkeypatch) -> None:
    from trisearch.errors import InputError

    case = Case(SPACE.search_map.with_(starts=SPACE.search_map.starts[:1]), Params(), "s3", 1,
                1, 0)
    monkeypatch.setitem(sys.modules, "trisearch.kernel", None)  # not importable
    with pytest.raises(InputError, match="kernel"):
        run_case(case, engine="kernel")
    with pytest.raises(InputError, match="engine"):
        run_case(case, engine="gpu")


def test_plugin_runs_the_example_on_another_map(tmp_path) -> None:
    """``pytest --trisearch-map examples/two_rooms.wkt examples/test_my_map.py`` (a subprocess:
    the plugin comes from the installed entry point); with a missing map the fixture fails."""
    base = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
            str(ROOT / "examples" / "test_my_map.py")]
    ok = subprocess.run(base + ["--trisearch-map", str(ROOT / "examples" / "two_rooms.wkt")],
                        cwd=ROOT,
                        capture_output=True, text=True, timeout=600)
    assert ok.returncode == 0 and "3 passed" in ok.stdout, ok.stdout + ok.stderr
    # two_rooms breaks its coverage certificate: completeness is not promised, said, not failed
    assert "VerdictWarning: completeness not promised" in ok.stdout, ok.stdout
    bad = subprocess.run(base + ["--trisearch-map", str(tmp_path / "nope.geojson"),
                                 "-o", "trisearch_map="], cwd=ROOT, capture_output=True,
                         text=True, timeout=600)
    assert bad.returncode == 1 and "--trisearch-map" in bad.stdout, bad.stdout


def test_kernel_and_reference_verify_the_same_examples(tmp_path) -> None:
    """The engine knob changes the engine, not the search: the same examples, the same
    worst values (the kernel's runs are the reference's), and the kernel's worst cases are
    written from reference re-runs that replay."""
    from trisearch.verify.onmap import verify_map

    space = MapSpace.of(load_builtin("paper-fig1"))
    kw = dict(robots=(2, 3), algorithms=("s3",), situations=(1,), examples=3, seed=5)
    ref = verify_map(space, out=tmp_path / "ref", engine="reference", **kw)
    ker = verify_map(space, out=tmp_path / "ker", engine="kernel", **kw)
    assert ref.passed and ker.passed and ref.examples == ker.examples == 3
    for label, w in ref.worst.items():
        assert ker.worst[label].value == pytest.approx(w.value, abs=1e-9), label
        assert ker.worst[label].case == w.case
    assert main(["replay", ker.worst["longest search"].directory]) == 0


def test_worst_cases_are_the_extremes_of_the_examples(tmp_path) -> None:
    """The longest search is the largest loop count of all examples (read from the progress
    lines), the longest stall is shorter than it, and the closest approach keeps the discs
    apart (>= 2 r_rob) while two robots came within one edge of each other."""
    import re

    from trisearch.verify.onmap import verify_map

    lines: list[str] = []
    found = verify_map(SPACE, robots=(1, 3), algorithms=("s1", "s3"), situations=(1,),
                       starts="random", targets="random", examples=8, seed=3,
                       out=tmp_path, progress=lines.append, write_worst=False)
    loops = [int(m.group(1)) for m in (re.search(r": (\d+) loops", s) for s in lines) if m]
    assert len(loops) == found.examples == 8 and len(set(loops)) > 1
    assert found.worst["longest search"].value == max(loops)
    assert found.worst["longest stall"].value < max(loops)
    if "closest approach" in found.worst:
        assert 2 * 0.25 <= found.worst["closest approach"].value <= 1.0 + 1e-9
    assert all(w.directory is None for w in found.worst.values())
    assert found.passed and not any("FAILS" in s for s in lines)


def test_absorption_bound_formula() -> None:
    from types import SimpleNamespace

    from trisearch.verify.checks import absorption_bound

    r = SimpleNamespace(V_a=10, robots=3)
    assert absorption_bound(r) == 80 * 10 * 30 + 10 * 10 * 4


def test_thorough_suites_get_a_longer_per_test_limit(tmp_path, monkeypatch) -> None:
    """The thorough profile runs 30-50x the examples: CI's 300 s per-test limit would cut a long
    property (the baselines' differential passes it on a loaded machine), so verify lifts it."""
    import pytest as pytest_module

    from trisearch.cli.verify import THOROUGH_TIMEOUT

    seen: list[list[str]] = []
    monkeypatch.setattr(pytest_module, "main", lambda argv: seen.append(list(argv)) or 0)
    for profile in ("ci", "thorough"):
        assert main(["verify", "--suite", str(ROOT / "properties"), "--profile", profile,
                     "--record", str(tmp_path / f"{profile}.json")]) == 0
    assert not any(a.startswith("--timeout") for a in seen[0])
    assert f"--timeout={THOROUGH_TIMEOUT}" in seen[1] and THOROUGH_TIMEOUT > 300
