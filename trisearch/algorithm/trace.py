"""Traces: one JSON object per line (JSON Lines), and :func:`replay`.

Line 1 is a header (map, parameters, variant, robots, situation, seed, cap, starts); then one
``"loop"`` line per loop k with positions p(k), flags f(k), the choosing order, communication
neighbours N_c (the position/flag/map/choice messages go along these links), vertices learnt
from shared maps, detections (broadcast), the stop reason, and, when the robots moved, the
choices p(k+1), their supports (eq. (1)), branches, routes V_r, BFS checks and motion times;
last a ``"result"`` line with the summary.  A run with faults (:mod:`trisearch.algorithm.faults`)
has a ``"faults"`` member in its header (the model: failures, rate, message loss), and its loop
lines list the failed robots (``"failed"``) and count the lost messages (``"lost"``); the draws
of the faults are part of the draw scheme, so a replay re-draws them from the seed.

:func:`replay` rebuilds the run *without* the random generator: it forces every robot to the
recorded choice, checks the choice lies in the support eq. (1) gives in that state, checks every
loop line and the summary agree, and returns the result.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from dataclasses import asdict
from pathlib import Path
from typing import Any

from trisearch.algorithm.choose import Choice
from trisearch.algorithm.faults import Faults
from trisearch.algorithm.loop import Engine, RunResult
from trisearch.algorithm.variants import Variant
from trisearch.algorithm.world import World
from trisearch.errors import InputError
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["ReplayError", "TRACE_VERSION", "read_trace", "replay", "trace_lines", "write_lines",
           "write_trace"]

TRACE_VERSION = 1


class ReplayError(InputError):
    """A trace that does not reproduce (or cannot be read)."""


def trace_header(result: RunResult) -> dict[str, Any]:
    """The first line of a trace."""
    header = {
        "type": "header", "version": TRACE_VERSION, "map": result.map_name,
        "map_source": result.map_source, "params": result.params.to_dict(),
        "variant": asdict(result.variant), "robots": result.robots,
        "situation": result.situation, "seed": result.seed, "max_loops": result.max_loops,
        "starts": [list(s) for s in result.starts],
    }
    faults = getattr(result, "faults", None)
    if faults is not None and faults.active:
        header["faults"] = faults.to_dict()
    return header


def trace_lines(result: RunResult) -> list[str]:
    """The whole trace of ``result`` as JSON strings (deterministic)."""
    lines = [json.dumps(trace_header(result), sort_keys=True)]
    lines += [json.dumps(r.to_dict(), sort_keys=True) for r in result.records]
    lines.append(json.dumps({"type": "result", **result.summary()}, sort_keys=True))
    return lines


def write_trace(result: RunResult, path: str | Path) -> None:
    """Write the trace of ``result`` to ``path`` (JSON Lines), atomically."""
    write_lines(trace_lines(result), path)


def write_lines(lines: list[str], path: str | Path) -> None:
    """Write JSON Lines atomically (a temporary file, then renamed into place: an interrupted
    write leaves no half trace).  Both engines' traces are written by this."""
    import tempfile

    target = Path(path)
    # a unique temporary file beside the target (two writers never share one), renamed over it
    fd, name = tempfile.mkstemp(prefix=f".{target.name[:40]}.", suffix=".tmp",
                                dir=target.parent if str(target.parent) else ".")
    tmp = Path(name)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write("\n".join(lines) + "\n")
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)  # mkstemp's 0600 would make the trace private
        os.replace(tmp, target)
    finally:
        if tmp.exists():
            tmp.unlink()


def read_trace(trace: str | Path | Iterable[str] | Iterable[dict]) -> list[dict[str, Any]]:
    """Parse a trace given as a path, a list of JSON lines or a list of dicts.

    Reading and the structural checks (header members and their types, loop numbering, one
    result line last) are :mod:`trisearch.io.records`; a bad trace raises :class:`ReplayError`.
    """
    from trisearch.io import bounded, check_trace_lines, loads_json, read_json_lines

    source = "trace"
    if isinstance(trace, (str, Path)):
        source = str(trace)
        out = read_json_lines(trace, what="trace", error=ReplayError)
    else:
        out = [item if isinstance(item, dict) else
               loads_json(item, source=f"trace line {n}", error=ReplayError)
               for n, item in enumerate(trace, 1)]
    if not out or not isinstance(out[0], dict) or out[0].get("type") != "header":
        raise ReplayError(f"{source}: the first line must be a header")
    if out[0].get("version") != TRACE_VERSION:
        raise ReplayError(f"{source}: version {bounded(out[0].get('version'))}, expected "
                          f"{TRACE_VERSION}")
    return check_trace_lines(out, source=source, error=ReplayError,
                             variant_fields=_variant_fields())


def _variant_fields() -> dict[str, type]:
    """Each field of :class:`Variant` and its type, for the header check."""
    import dataclasses

    kinds = {"str": str, "bool": bool, "int": int, "float": float}
    return {f.name: kinds.get(str(f.type), object) for f in dataclasses.fields(Variant)}


def _load_map(header: dict[str, Any]) -> SearchMap:
    from trisearch.maps import load_builtin, load_map

    source = header.get("map_source") or ""
    if source.startswith("builtin:"):
        return load_builtin(source.split(":", 1)[1])
    if source:
        return load_map(source)
    raise ReplayError("trace: the map is not named in the header; pass search_map=")


def replay(trace: str | Path | Iterable[str] | Iterable[dict], *,
           search_map: SearchMap | None = None) -> RunResult:
    """Re-run a trace with its recorded choices; raise :class:`ReplayError` on any difference."""
    items = read_trace(trace)
    header = items[0]
    loops = [d for d in items[1:] if d.get("type") == "loop"]
    results = [d for d in items[1:] if d.get("type") == "result"]
    params = Params.from_mapping(header["params"], source="trace header")
    variant = Variant(**header["variant"])
    smap = search_map if search_map is not None else _load_map(header)
    robots = int(header["robots"])
    world = World.build(smap, params, robots=robots)
    starts = [tuple(s) for s in header["starts"]]
    try:
        faults = Faults.from_dict(header.get("faults"), source="trace header: faults")
    except InputError as exc:
        raise ReplayError(str(exc)) from None
    engine = Engine(world, robots=robots, situation=int(header["situation"]), variant=variant,
                    starts=starts, max_loops=int(header["max_loops"]), seed=header.get("seed") or 0,
                    faults=faults)

    if header.get("engine") == "kernel":
        return _replay_positions(engine, loops, results)

    def chooser(k: int, i: int, choice: Choice) -> int:
        try:
            v = tuple(loops[k]["choices"][i])
            route = tuple(tuple(w) for w in loops[k]["routes"][i])
        except (IndexError, KeyError, TypeError):
            raise ReplayError(f"trace: loop {k} has no recorded choice for robot {i}") from None
        for n in range(len(choice.support)):
            if choice.outcome(n) == (v, route):
                return n
        raise ReplayError(f"trace: loop {k} robot {i} chose {list(v)} (route of "
                          f"{len(route)} steps), which eq. (1) does not allow here")

    while not engine.finished:
        k = engine.loop
        if k >= len(loops):
            raise ReplayError(f"trace: ends after {len(loops)} loops but the search goes on")
        rec = engine.step(chooser).to_dict()
        if rec != loops[k]:
            diff = sorted(key for key in rec if rec.get(key) != loops[k].get(key))
            raise ReplayError(f"trace: loop {k} differs in {', '.join(diff)}")
    result = engine.result()
    if len(loops) != len(result.records):
        raise ReplayError(f"trace: {len(loops)} loop lines, the replay stopped after "
                          f"{len(result.records)}")
    if results:  # pragma: no branch - read_trace requires the result line last
        expected = {k: v for k, v in results[-1].items() if k != "type"}
        got = json.loads(json.dumps(result.summary()))
        if got != expected:
            diff = sorted(key for key in got if got.get(key) != expected.get(key))
            raise ReplayError(f"trace: the summary differs in {', '.join(diff)}")
    return result


def _replay_positions(engine: Engine, loops: list[dict[str, Any]],
                      results: list[dict[str, Any]]) -> RunResult:
    """A kernel trace (positions only): the reference, drawing with the header's seed, must
    stand where the trace says at every loop and end with the same summary."""
    while not engine.finished:
        k = engine.loop
        if k >= len(loops):
            raise ReplayError(f"trace: ends after {len(loops)} loops but the search goes on")
        rec = engine.step()
        got = [list(p) for p in rec.positions]
        if got != loops[k].get("positions") or rec.stop != loops[k].get("stop"):
            raise ReplayError(f"trace: loop {k}: the reference engine stands at {got[:4]}... "
                              f"(stop {rec.stop}), the kernel trace says "
                              f"{str(loops[k].get('positions'))[:60]} "
                              f"(stop {loops[k].get('stop')})")
    result = engine.result()
    if len(loops) != len(result.records):
        raise ReplayError(f"trace: {len(loops)} loop lines, the reference stopped after "
                          f"{len(result.records)}")
    if results:  # pragma: no branch - read_trace requires the result line last
        expected = {k: v for k, v in results[-1].items() if k != "type"}
        got_summary = json.loads(json.dumps(result.summary()))
        diff = sorted(key for key in got_summary
                      if not _close_json(got_summary.get(key), expected.get(key)))
        if diff:
            raise ReplayError(f"trace: the summary differs in {', '.join(diff)}")
    return result


def _close_json(a: Any, b: Any) -> bool:
    """Equal, numbers to 1e-6 (the kernel sums motion times in another order)."""
    if isinstance(a, float) or isinstance(b, float):
        try:
            return abs(float(a) - float(b)) <= 1e-6
        except (TypeError, ValueError):
            return False
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_close_json(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_close_json(a[k], b[k]) for k in a)
    return a == b
