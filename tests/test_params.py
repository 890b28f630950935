"""The parameter object: defaults, validation, TOML, CLI flags."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from trisearch.cli.common import params_from_args
from trisearch.cli.main import build_parser
from trisearch.errors import InputError
from trisearch.params import Params


def test_defaults_are_the_smallest_the_assumptions_allow() -> None:
    p = Params()
    assert math.isclose(p.r_safe, p.r_rob + p.e)  # Def. 2.2
    assert math.isclose(p.r_so, p.a + p.r_safe)  # Ass. 2.5
    assert math.isclose(p.r_st, p.a + p.r_safe)  # Ass. 2.6
    assert math.isclose(p.r_c, 2 * p.a + p.e)  # Ass. 2.7


@pytest.mark.parametrize("bad", [
    {"a": 0}, {"a": -1.0}, {"r_st": float("nan")}, {"r_c": float("inf")}, {"e": -0.1},
    {"r_safe": "1"}, {"max_bfs_checks": 0}, {"max_bfs_checks": 2.5}, {"a": True},
    {"r_safe": 0.2},
])
def test_invalid_parameters_raise(bad: dict) -> None:
    with pytest.raises(InputError, match=next(iter(bad)).split("_")[0]):
        Params(**bad)


def test_toml_and_flags_override(tmp_path: Path) -> None:
    cfg = tmp_path / "p.toml"
    cfg.write_text("[params]\na = 2.0\nr_st = 3.0\nmax_bfs_checks = 40\n")
    p = Params.from_toml(cfg)
    assert (p.a, p.r_st, p.max_bfs_checks, p.r_rob) == (2.0, 3.0, 40, 0.25)
    args = build_parser().parse_args(["params", "--config", str(cfg), "--r-st", "4.5"])
    q = params_from_args(args)
    assert (q.a, q.r_st) == (2.0, 4.5)
    again = tmp_path / "again.toml"
    again.write_text(q.to_toml())
    assert Params.from_toml(again) == q


def test_bad_toml_files(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cannot read"):
        Params.from_toml(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("a = = 1")
    with pytest.raises(InputError, match="not valid TOML"):
        Params.from_toml(bad)
    unknown = tmp_path / "u.toml"
    unknown.write_text("radius = 1.0")
    with pytest.raises(InputError, match="unknown parameter.*radius"):
        Params.from_toml(unknown)


@pytest.mark.parametrize("value", ["false", "0", "0.0"])
def test_max_bfs_checks_only_none_means_unbounded(tmp_path: Path, value: str) -> None:
    cfg = tmp_path / "p.toml"
    cfg.write_text(f"max_bfs_checks = {value}\n")
    with pytest.raises(InputError, match="max_bfs_checks"):
        Params.from_toml(cfg)
    cfg.write_text('max_bfs_checks = "none"\n')
    assert Params.from_toml(cfg).max_bfs_checks is None
