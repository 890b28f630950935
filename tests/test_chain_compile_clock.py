"""The compiled explorer's time limit counts exploration, not numba's compile of the explorer.

A cold first run of `trisearch markov --example path-4 ... --max-seconds 120` on a loaded
machine was once refused as "exploration passed 120 s with 3 states found": the compile was on
the clock.  These tests drive the explorer with a fake clock and a stand-in for numba's
dispatcher whose first call "takes" 1000 s, as a cold compile does.
"""

from __future__ import annotations

from typing import Any

import pytest

import trisearch.kernel.chain as kchain
from trisearch.kernel.chain import build_chain_compiled
from trisearch.markov import example
from trisearch.markov.chain import StateSpaceTooLarge


class _Clock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


class _SlowFirstCall:
    """Numba's dispatcher as seen cold: no signatures, and the first call takes ``first``
    seconds of the clock (the compile); later calls take ``each``."""

    def __init__(self, real: Any, clock: _Clock, first: float, each: float) -> None:
        self.real, self.clock, self.first, self.each = real, clock, first, each
        self.signatures: list[Any] = []

    def __call__(self, *args: Any) -> Any:
        self.clock.now += self.each if self.signatures else self.first
        self.signatures.append("compiled")
        return self.real(*args)


def test_a_cold_compile_is_not_counted_against_max_seconds(monkeypatch: pytest.MonkeyPatch
                                                           ) -> None:
    clock = _Clock()
    monkeypatch.setattr(kchain, "expand", _SlowFirstCall(kchain.expand, clock, 1000.0, 0.0))
    chain = build_chain_compiled(*example("path-4"), robots=1, algorithm="s3", situation=2,
                                 max_seconds=120.0, clock=clock)
    assert len(chain.stop) > 1 and clock.now == 1000.0


def test_the_exploration_itself_is_still_limited(monkeypatch: pytest.MonkeyPatch) -> None:
    clock = _Clock()
    monkeypatch.setattr(kchain, "expand", _SlowFirstCall(kchain.expand, clock, 1000.0, 200.0))
    monkeypatch.setattr(kchain, "BATCH", 1)  # one state per call: every call after the first
    with pytest.raises(StateSpaceTooLarge, match="exploration passed 120 s"):
        build_chain_compiled(*example("path-4"), robots=1, algorithm="s3", situation=2,
                             max_seconds=120.0, clock=clock)


def test_the_notice_is_given_only_while_the_explorer_is_not_compiled(
        monkeypatch: pytest.MonkeyPatch) -> None:
    build_chain_compiled(*example("path-4"), robots=1, algorithm="s3", situation=2)
    assert kchain.compile_notice() is None  # compiled in this process
    monkeypatch.setattr(kchain, "_ready", lambda dispatcher: False)
    assert "compiling the chain explorer" in (kchain.compile_notice() or "")
