"""Counterexample directories (verify/counterexample.py) at their edges (issue 27): written
again in place, a failed write leaves nothing behind, a run too large for the player still gets
its directory, a relative root is named as given, and a directory that is not one (or whose
run.json is broken) is refused with a one-line InputError naming the file."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from trisearch.algorithm import simulate
from trisearch.errors import InputError
from trisearch.maps import load_builtin
from trisearch.params import Params
from trisearch.verify.counterexample import (
    failing_loop,
    load_counterexample,
    write_counterexample,
)


@pytest.fixture(scope="module")
def small_run():  # noqa: ANN201
    m = load_builtin("paper-fig1")
    return m, simulate(m, robots=2, situation=1, seed=4, max_loops=4)


def _write(root: Path | str, small_run, failures=("loop 2: demo",)) -> Path:  # noqa: ANN001
    m, run = small_run
    return write_counterexample(root, "demo", m, Params(), run, list(failures),
                                algorithm="s3", seed=4)


def test_written_again_in_place_and_read_back(tmp_path, small_run) -> None:
    """The same case twice is one directory (its name is the case's hash), replaced whole."""
    first = _write(tmp_path, small_run)
    (first / "stale.txt").write_text("old")
    again = _write(tmp_path, small_run)
    assert again == first and not (first / "stale.txt").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == [first.name]
    ce = load_counterexample(first)
    assert (ce.property, ce.algorithm, ce.robots, ce.situation, ce.seed, ce.failures,
            ce.max_loops) == ("demo", "s3", 2, 1, 4, ("loop 2: demo",), 4)
    assert ce.rerun().paths == small_run[1].paths


def test_a_failed_write_leaves_nothing(tmp_path, small_run, monkeypatch) -> None:
    import trisearch.verify.counterexample as ce

    def broken(*_a, **_k) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(ce, "write_trace", broken)
    with pytest.raises(OSError, match="disk full"):
        _write(tmp_path, small_run)
    assert list(tmp_path.iterdir()) == []  # neither the half-built copy nor a final one


def test_a_run_too_large_for_the_player_has_no_player(tmp_path, small_run,
                                                      monkeypatch) -> None:
    import trisearch.plotting.player as player

    def too_large(*_a, **_k) -> None:
        raise InputError("player: too many frames")

    monkeypatch.setattr(player, "write_player", too_large)
    d = _write(tmp_path, small_run)
    assert not (d / "player.html").exists() and (d / "picture.png").is_file()


def test_a_relative_root_is_named_as_given(tmp_path, small_run, monkeypatch) -> None:
    """The README's replay command names the directory as the caller gave it (relative), and
    a case without failures is written as one on which the property holds."""
    monkeypatch.chdir(tmp_path)
    d = _write(Path("out"), small_run, failures=())
    readme = (tmp_path / d / "README.md").read_text()
    assert f"trisearch replay out/{d.name}\n" in readme
    assert readme.startswith("# A case on which it holds: `demo`")


def test_failing_loop_is_the_first_named_loop() -> None:
    assert failing_loop(["robots touch", "loop 12: swap", "loop 3: follow"]) == 12
    assert failing_loop(["no loop here"]) is None and failing_loop([]) is None


@pytest.fixture(scope="module")
def stored(tmp_path_factory, small_run) -> Path:
    return _write(tmp_path_factory.mktemp("ce"), small_run)


def test_not_a_counterexample_directory(tmp_path) -> None:
    with pytest.raises(InputError, match=r"^.*: not a counterexample directory \(no run\.json\)$"):
        load_counterexample(tmp_path)


def _broken_copy(stored: Path, tmp_path: Path, run_json: str) -> Path:
    d = tmp_path / "copy"
    shutil.copytree(stored, d)
    (d / "run.json").write_text(run_json)
    return d


def test_run_json_that_is_not_json(stored, tmp_path) -> None:
    d = _broken_copy(stored, tmp_path, "{not json")
    with pytest.raises(InputError, match=r"run\.json: not valid JSON \("):
        load_counterexample(d)


@pytest.mark.parametrize("cap", [0, -1, True, 2.5, "10", 10**9 + 1])
def test_run_json_with_a_bad_loop_cap(stored, tmp_path, cap) -> None:
    run = json.loads((stored / "run.json").read_text())
    d = _broken_copy(stored, tmp_path, json.dumps({**run, "max_loops": cap}))
    with pytest.raises(InputError, match=r"run\.json: 'max_loops' must be an integer in "
                                         r"\[1, 10\*\*9\]$"):
        load_counterexample(d)


@pytest.mark.parametrize("cap", [None, 1, 10**9])
def test_run_json_with_a_good_loop_cap(stored, tmp_path, cap) -> None:
    run = json.loads((stored / "run.json").read_text())
    d = _broken_copy(stored, tmp_path, json.dumps({**run, "max_loops": cap}))
    assert load_counterexample(d).max_loops == cap


def test_a_run_with_faults_keeps_them_and_its_own_name(tmp_path, small_run) -> None:
    """Faults are part of the case: stored in run.json, read back, and in the name's hash."""
    from trisearch.algorithm.faults import Faults, RobotFailure

    m, _ = small_run
    faults = Faults((RobotFailure(1, 2, "stay"),))
    run = simulate(m, robots=2, situation=1, seed=4, max_loops=4, faults=faults)
    d = write_counterexample(tmp_path, "demo", m, Params(), run, ["loop 2: demo"],
                             algorithm="s3", seed=4)
    plain = _write(tmp_path, small_run)
    assert d != plain
    ce = load_counterexample(d)
    assert ce.faults == faults and ce.rerun().paths == run.paths
    assert load_counterexample(plain).faults.active is False
