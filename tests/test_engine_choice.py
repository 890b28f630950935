"""``run --engine auto`` (its default): the reference on small maps, the kernel on big ones
(said on stderr); an explicit --engine is obeyed silently."""

from __future__ import annotations

import json

import pytest
from shapely.geometry import box

from trisearch.cli.engine_choice import KERNEL_FROM, choose_engine, estimated_vertices
from trisearch.cli.main import main
from trisearch.maps import load_builtin
from trisearch.maps.model import SearchMap
from trisearch.params import Params


def test_auto_picks_by_size_and_robots(capsys: pytest.CaptureFixture[str]) -> None:
    p = Params()
    small = load_builtin("paper-fig1")
    big = SearchMap(area=box(0.0, 0.0, 150.0, 150.0), name="open-150m")
    assert estimated_vertices(big, p) > KERNEL_FROM > estimated_vertices(small, p)
    assert choose_engine("auto", small, p, 3) == ("reference", None)
    engine, said = choose_engine("auto", big, p, 3)
    assert engine == "kernel" and said is not None and "--engine auto" in said
    # more robots: the reference slows down per robot-step, the kernel is picked earlier
    mid = SearchMap(area=box(0.0, 0.0, 80.0, 80.0), name="open-80m")
    assert choose_engine("auto", mid, p, 1)[0] == "reference"
    assert choose_engine("auto", mid, p, 16)[0] == "kernel"
    for engine in ("reference", "kernel"):
        assert choose_engine(engine, big, p, 3) == (engine, None)
    assert capsys.readouterr().err == ""


def test_run_default_is_auto_and_gives_the_reference_json(
        capsys: pytest.CaptureFixture[str]) -> None:
    args = ["run", "--builtin", "paper-fig1", "--robots", "2", "--json"]
    assert main(args) == 0
    out, err = capsys.readouterr()
    assert "--engine auto" not in err  # the reference is picked silently
    assert main([*args, "--engine", "reference"]) == 0
    assert json.loads(out) == json.loads(capsys.readouterr().out)


def test_auto_says_when_it_picks_the_kernel(tmp_path, capsys: pytest.CaptureFixture[str],
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    from trisearch.cli import engine_choice

    monkeypatch.setattr(engine_choice, "KERNEL_FROM", 10)  # paper-fig1 counts as big
    args = ["run", "--builtin", "paper-fig1", "--robots", "2", "--json"]
    assert main(args) == 0
    out, err = capsys.readouterr()
    assert "trisearch run: engine kernel (--engine auto" in err
    assert main([*args, "--engine", "reference"]) == 0
    assert json.loads(out) == json.loads(capsys.readouterr().out)
