"""What one report build knows: the map, the checks, the runs and their numbers.

:class:`Context` is filled in by :mod:`trisearch.report.build` and read by the section
builders (:mod:`trisearch.report.sections`, :mod:`trisearch.report.correctness_blocks`).
"""

from __future__ import annotations

import shlex
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from trisearch.params import Params

__all__ = ["Context"]


@dataclass
class Context:
    """Everything one report build knows; filled in by :mod:`trisearch.report.build`."""

    search_map: Any
    params: Params
    opts: Any
    acc: Any
    results: list[Any]
    world: Any
    world_error: str
    verification: dict[str, Any] | None
    verification_path: Path | None
    spec_items: list[dict[str, Any]] | None
    spec_dir: Path | None
    out: Path
    t_start: float
    runs: dict[tuple[str, int], list[Any]] = field(default_factory=dict)
    curves: dict[tuple[str, int], list[Any]] = field(default_factory=dict)
    stats: dict[tuple[str, int], dict[str, Any]] = field(default_factory=dict)
    exact: dict[str, Any] = field(default_factory=dict)
    players: list[dict[str, Any]] = field(default_factory=list)
    counterexample_dirs: list[str] = field(default_factory=list)
    guarantees: list[dict[str, Any]] = field(default_factory=list)  # report/guarantees.py
    trace: list[dict[str, Any]] | None = None
    version: str = ""
    git: str = ""
    generated: str = ""

    @property
    def configs(self) -> list[tuple[str, int]]:
        """(algorithm, robots) of every run configuration, in page order."""
        return [(alg, m) for m in self.opts.robots for alg in self.opts.algorithms]

    @property
    def failed(self) -> list[Any]:
        """The checks that do not hold."""
        return [r for r in self.results if not r.holds]

    @property
    def command(self) -> str:
        """The command line shown on the page."""
        return self.opts.command or "trisearch report (called from Python)"

    @property
    def sit(self) -> str:
        """The situation as the paper writes it (I or II)."""
        return "I" if self.opts.situation == 1 else "II"

    @property
    def map_arg(self) -> str:
        """The map argument of the equivalent commands."""
        return " ".join(shlex.quote(a) for a in self.opts.map_args)

    @property
    def par_sp(self) -> str:
        """The parameter arguments of the equivalent commands (with a leading space)."""
        par = " ".join(shlex.quote(a) for a in self.opts.param_args)
        return f" {par}" if par else ""

    @property
    def check_cmd(self) -> str:
        """The ``trisearch check`` command behind map.png."""
        return f"trisearch check {self.map_arg}{self.par_sp} --plot map.png"

    def unpack_map(self) -> tuple[Any, Params, Any, Any, list[Any]]:
        return self.search_map, self.params, self.opts, self.acc, self.results

    def unpack_runs(self) -> tuple[Any, dict, dict, dict, dict]:
        return self.world, self.runs, self.curves, self.stats, self.exact

    def unpack_records(self) -> tuple[Any, Path | None, Any, Path | None, Path]:
        return (self.verification, self.verification_path, self.spec_items, self.spec_dir,
                self.out)

    def unpack_words(self) -> tuple[list[tuple[str, int]], list[Any], str, str, str, str]:
        return self.configs, self.failed, self.command, self.sit, self.map_arg, self.par_sp
