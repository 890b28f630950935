"""The fuzz property of issue 14, on a small budget: every hostile input either works or is
refused with one line -- no traceback, no hang over ``T`` seconds, no memory over ``M``.

The inputs are :func:`trisearch._hostile.hostile_inputs`: structural and byte-level mutants
of every kind of file trisearch reads.  ``python benchmarks/fuzz.py`` runs the same rule on
10^5 inputs and more.
"""

from __future__ import annotations

import contextlib
import io
import resource
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from trisearch._hostile import KINDS, attempt, hostile_inputs, judge, mutate, seeds, time_limit
from trisearch.cli.main import main

#: No single input may take longer (seconds) ...
T = 20.0
#: ... or raise the process's peak memory by more than this (KiB, ru_maxrss units on Linux).
M = 1024 * 1024

_SMALL = settings(max_examples=200, deadline=None, derandomize=True,
                  suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def _peak() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


@pytest.mark.parametrize("kind", KINDS)
def test_every_seed_works(kind: str, tmp_path: Path) -> None:
    """The seeds are valid inputs, so the mutants start from something that works."""
    result = attempt(kind, seeds()[kind], tmp_path)
    assert result.outcome == "works", result.detail


@_SMALL
@given(hostile_inputs())
def test_hostile_input_works_or_is_one_line(case: tuple[str, bytes]) -> None:
    kind, payload = case
    before = _peak()
    with tempfile.TemporaryDirectory() as d:
        result = attempt(kind, payload, d, seconds=T)
    verdict = judge(result)
    assert verdict.ok, f"{kind}: {verdict.reason}"
    assert _peak() - before <= M, f"{kind}: memory grew by {(_peak() - before) // 1024} MiB"


def _cli(argv: list[str]) -> tuple[int, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), time_limit(T):
        code = main(argv)
    return code, err.getvalue()


@pytest.mark.parametrize("kind", ["geojson", "wkt", "yaml", "pgm"])
@pytest.mark.parametrize("seed", range(6))
def test_hostile_map_through_the_cli(kind: str, seed: int, tmp_path: Path) -> None:
    """The whole ``trisearch check`` on a mutant map: exit 0 or 1 (it works) or 2 with one
    line on stderr; never an exception out of ``main``."""
    import random

    payload = mutate(kind, random.Random(1000 * seed + KINDS.index(kind)))
    path = tmp_path / f"m.{ {'geojson': 'geojson', 'wkt': 'wkt'}.get(kind, 'yaml') }"
    if kind == "pgm":
        (tmp_path / "fuzz.pgm").write_bytes(payload)
        path.write_bytes(seeds()["yaml"])
    else:
        path.write_bytes(payload)
    code, err = _cli(["check", str(path), "--json", "--max-vertices", "20000"])
    assert code in (0, 1, 2), err
    if code == 2:
        assert err.count("\n") == 1 and err.startswith("trisearch check: error: "), err
