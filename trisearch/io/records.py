"""Checks of the JSON records trisearch reads back: trace lines, counterexample ``run.json``.

A trace (JSON Lines) is: one ``header`` line, then ``loop`` lines numbered 0, 1, ..., then
exactly one ``result`` line, last.  Every member the replay reads is checked for presence and
type here, so a malformed trace is refused with one line instead of a ``KeyError`` deep in
the replay -- and a trace whose header or result line was tampered with cannot "reproduce".

>>> try:
...     check_trace_lines([{"type": "header"}], source="t.jsonl")
... except InputError as exc:
...     print(str(exc)[:39])
t.jsonl: header: missing member(s) map,
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from trisearch.errors import InputError
from trisearch.io.formats import loads_json
from trisearch.io.limits import MAX_POINTS, MAX_ROBOTS, bounded, shown_path
from trisearch.io.read import read_text

__all__ = ["check_counterexample_run", "check_drawn_trace", "check_trace_header",
           "check_trace_lines", "read_json_lines"]

#: Largest lattice coordinate a drawn trace may hold (far beyond any map's grid).
MAX_LATTICE = 10**7

_HEADER = ("map", "map_source", "max_loops", "params", "robots", "seed", "situation", "starts",
           "variant", "version")
_VARIANT = {"name": str, "repulsion": bool, "bfs": bool, "ordered": bool, "head_on": str}
_LOOP = ("loop", "positions")
_RESULT = ("loops", "terminated", "robots", "situation", "seed")
_RUN = {"property": str, "algorithm": str, "robots": int, "situation": int, "seed": int}


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _int(d: dict[str, Any], key: str, where: str, error: type[InputError], *, lo: int,
         hi: int) -> int:
    v = d.get(key)
    if not _is_int(v) or not lo <= v <= hi:
        raise error(f"{where}: '{key}' must be an integer in {lo}..{hi}, got {bounded(v)}")
    return v


def _vertex(v: Any) -> bool:
    return isinstance(v, list) and len(v) == 2 and all(_is_int(c) for c in v)


def check_trace_header(header: Any, *, source: str, error: type[InputError] = InputError,
                       variant_fields: Mapping[str, type] | None = None) -> dict[str, Any]:
    """Check the header line of a trace (types and ranges of every member the replay uses).

    ``variant_fields`` maps each field of the algorithm variant to its type (the caller
    knows the :class:`~trisearch.algorithm.variants.Variant` of this version); the header's
    ``variant`` must hold ``name`` and only such fields, each of its type.
    """
    where = f"{source}: header"
    if not isinstance(header, dict) or header.get("type") != "header":
        raise error(f"{source}: the first line must be a header object")
    missing = [k for k in _HEADER if k not in header]
    if missing:
        raise error(f"{where}: missing member(s) {', '.join(missing)}")
    if not _is_int(header["version"]):
        raise error(f"{where}: 'version' must be an integer, got {bounded(header['version'])}")
    for key in ("map", "map_source"):
        if not isinstance(header[key], str):
            raise error(f"{where}: '{key}' must be a string, got {bounded(header[key])}")
    if not isinstance(header["params"], dict) or not header["params"]:
        raise error(f"{where}: 'params' must be a non-empty object, got "
                    f"{bounded(header['params'])}")
    variant = header["variant"]
    known = dict(variant_fields or _VARIANT)
    if not isinstance(variant, dict) or "name" not in variant or not set(variant) <= set(known):
        raise error(f"{where}: 'variant' must be an object with 'name' and some of "
                    f"{', '.join(sorted(known))}, got {bounded(variant)}")
    for key, value in variant.items():
        kind = known[key]
        if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
            raise error(f"{where}: variant.{key} must be {kind.__name__}, got "
                        f"{bounded(value)}")
    robots = _int(header, "robots", where, error, lo=1, hi=MAX_ROBOTS)
    _int(header, "situation", where, error, lo=1, hi=2)
    _int(header, "max_loops", where, error, lo=1, hi=10**12)
    if header["seed"] is not None:
        _int(header, "seed", where, error, lo=0, hi=2**64 - 1)
    starts = header["starts"]
    if not isinstance(starts, list) or len(starts) != robots or not all(
            _vertex(s) for s in starts):
        raise error(f"{where}: 'starts' must be {robots} lattice vertices [i, j], got "
                    f"{bounded(starts)}")
    return header


def check_trace_lines(items: list[Any], *, source: str, error: type[InputError] = InputError,
                      variant_fields: Mapping[str, type] | None = None
                      ) -> list[dict[str, Any]]:
    """Check the structure of a parsed trace: header, loops 0..n-1, one result line last."""
    if not items:
        raise error(f"{source}: empty trace")
    check_trace_header(items[0], source=source, error=error, variant_fields=variant_fields)
    for n, item in enumerate(items[1:-1], 2):
        if not isinstance(item, dict) or item.get("type") != "loop":
            kind = item.get("type") if isinstance(item, dict) else type(item).__name__
            raise error(f"{source}: line {n}: expected a loop line, got type {bounded(kind)}")
        missing = [k for k in _LOOP if k not in item]
        if missing:
            raise error(f"{source}: line {n}: missing member(s) {', '.join(missing)}")
        if item["loop"] != n - 2 or not _is_int(item["loop"]):
            raise error(f"{source}: line {n}: 'loop' must be {n - 2}, got "
                        f"{bounded(item['loop'])}")
    last = items[-1]
    if len(items) < 2 or not isinstance(last, dict) or last.get("type") != "result":
        raise error(f"{source}: the last line must be the result line (type 'result')")
    missing = [k for k in _RESULT if k not in last]
    if missing:
        raise error(f"{source}: result line: missing member(s) {', '.join(missing)}")
    return items


def _finite(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) \
        and abs(v) <= 1e12


def _vertices(value: Any, n: int) -> bool:
    return isinstance(value, list) and len(value) == n and all(
        _vertex(v) and all(abs(c) <= MAX_LATTICE for c in v) for v in value)


def _check_loop_fields(item: dict[str, Any], robots: int, where: str,
                       error: type[InputError]) -> None:
    """Every member of one loop line that the pictures and the player draw."""
    def bad(key: str, want: str) -> InputError:
        return error(f"{where}: '{key}' must be {want}, got {bounded(item.get(key))}")

    if not _vertices(item.get("positions"), robots):
        raise bad("positions", f"{robots} lattice vertices [i, j]")
    if item.get("choices") is not None and not _vertices(item["choices"], robots):
        raise bad("choices", f"{robots} lattice vertices [i, j]")
    branches = item.get("branches")
    if branches is not None and not (isinstance(branches, list) and len(branches) == robots
                                     and all(isinstance(b, str) for b in branches)):
        raise bad("branches", f"a list of {robots} branch names")
    moves = item.get("moves")
    if moves is not None and not (isinstance(moves, list) and len(moves) == robots and all(
            isinstance(m, list) and len(m) == 2 and all(_finite(t) and t >= 0 for t in m)
            for m in moves)):
        raise bad("moves", f"{robots} pairs [t_rot, t_trans] of seconds >= 0")
    if "duration" in item and not (_finite(item["duration"]) and item["duration"] >= 0):
        raise bad("duration", "a finite number of seconds >= 0")
    detections = item.get("detections")
    if detections is not None and not (isinstance(detections, list) and all(
            isinstance(d, list) and len(d) == 2 and all(_is_int(c) for c in d)
            for d in detections)):
        raise bad("detections", "a list of pairs [robot, target]")


def _check_found(found: Any, where: str, error: type[InputError]) -> None:
    if not isinstance(found, list):
        raise error(f"{where}: 'targets_found' must be a list, got {bounded(found)}")
    for f in found:
        if not isinstance(f, dict) or not all(_is_int(f.get(k)) and f[k] >= 0
                                              for k in ("target", "loop")) or (
                "robot" in f and not _is_int(f["robot"])):
            raise error(f"{where}: 'targets_found' entries must hold integers 'target' and "
                        f"'loop' >= 0 (and 'robot'), got {bounded(f)}")


def check_drawn_trace(items: list[dict[str, Any]], *, source: str,
                      error: type[InputError] = InputError) -> list[dict[str, Any]]:
    """Check the types and shapes of every member a picture of the trace draws (for
    ``replay --no-check``, which re-runs nothing): positions, choices, branches, moves,
    durations and detections of each loop line, ``targets_found`` of the result line.

    ``items`` has passed :func:`check_trace_lines` (header, loop numbering, result last).
    """
    robots = items[0]["robots"]
    for n, item in enumerate(items[1:-1], 2):
        _check_loop_fields(item, robots, f"{source}: line {n}", error)
    _check_found(items[-1].get("targets_found", []), f"{source}: result line", error)
    return items


def read_json_lines(path: str | Path, *, what: str = "trace",
                    error: type[InputError] = InputError) -> list[Any]:
    """Read a JSON Lines file through the size and depth limits (blank lines skipped)."""
    text = read_text(path, what=what, error=error)
    out = []
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        if len(out) > 10 * MAX_POINTS:
            raise error(f"{shown_path(path)}: more than {10 * MAX_POINTS} lines")
        out.append(loads_json(line, source=f"{shown_path(path)}: line {n}", error=error))
    return out


def check_counterexample_run(run: Any, *, source: str, error: type[InputError] = InputError
                             ) -> dict[str, Any]:
    """Check a counterexample's ``run.json``: property, algorithm, robots, situation, seed."""
    if not isinstance(run, dict):
        raise error(f"{source}: expected a JSON object")
    for key, kind in _RUN.items():
        if key not in run:
            raise error(f"{source}: missing member '{key}'")
        v = run[key]
        if kind is int and not _is_int(v) or kind is str and not isinstance(v, str):
            raise error(f"{source}: '{key}' must be {kind.__name__}, got {bounded(v)}")
    _int(run, "robots", source, error, lo=1, hi=MAX_ROBOTS)
    _int(run, "situation", source, error, lo=1, hi=2)
    _int(run, "seed", source, error, lo=0, hi=2**64 - 1)
    failures = run.get("failures", [])
    if not isinstance(failures, list) or not all(isinstance(f, str) for f in failures):
        raise error(f"{source}: 'failures' must be a list of strings")
    return run
