"""Replay (algorithm/trace.py) refuses every way a trace can disagree with its re-run (issue
27: these branches had no test): a trace that stops early or goes on, a missing or disallowed
choice, a loop or a summary that differs, a header without a map or with bad faults, a kernel
trace (positions only) whose positions or summary differ; and an interrupted write leaves no
temporary file."""

from __future__ import annotations

import json
import os

import pytest

from trisearch.algorithm import ReplayError, replay, simulate, trace_lines
from trisearch.algorithm.trace import _close_json, read_trace, write_lines
from trisearch.maps import load_builtin

FIG1 = load_builtin("paper-fig1")
RUN = simulate(FIG1, robots=2, situation=1, seed=4, max_loops=25)  # cut at the cap
LINES = trace_lines(RUN)


def _doc(n: int) -> dict:
    return json.loads(LINES[n])


def _with(n: int, doc: dict, lines: list[str] = LINES) -> list[str]:
    return [*lines[:n], json.dumps(doc), *lines[n + 1:]]


def _kernel_lines() -> list[str]:
    """The reference's trace as a kernel writes one: the header says so, loops keep positions."""
    header = dict(_doc(0), engine="kernel")
    loops = [{k: v for k, v in json.loads(line).items() if k in ("type", "loop", "positions",
                                                                 "stop")}
             for line in LINES[1:-1]]
    return [json.dumps(header), *map(json.dumps, loops), LINES[-1]]


def test_the_run_is_cut_at_the_cap_and_replays() -> None:
    assert RUN.loops == 25 and len(LINES) == len(RUN.records) + 2
    assert replay(LINES).paths == RUN.paths
    assert replay([json.loads(x) for x in LINES]).paths == RUN.paths  # dicts, not strings


def test_a_trace_that_ends_early() -> None:
    cut = [*LINES[:3], LINES[-1]]  # header, loops 0 and 1, the result
    with pytest.raises(ReplayError, match="^trace: ends after 2 loops but the search goes on$"):
        replay(cut)


def test_a_trace_that_goes_on() -> None:
    last = _doc(len(LINES) - 2)
    extra = dict(last, loop=last["loop"] + 1)
    lines = [*LINES[:-1], json.dumps(extra), LINES[-1]]
    n = len(RUN.records)
    with pytest.raises(ReplayError, match=rf"^trace: {n + 1} loop lines, the replay "
                                          rf"stopped after {n}$"):
        replay(lines)


def test_a_loop_without_the_robots_choice() -> None:
    loop1 = _doc(2)
    loop1["choices"] = loop1["choices"][:1]
    with pytest.raises(ReplayError, match="^trace: loop 1 has no recorded choice for robot 1$"):
        replay(_with(2, loop1))


def test_a_loop_that_differs_in_a_recorded_field() -> None:
    loop1 = _doc(2)
    loop1["checks"] = [c + 1 for c in loop1["checks"]]
    with pytest.raises(ReplayError, match="^trace: loop 1 differs in checks$"):
        replay(_with(2, loop1))


def test_a_summary_that_differs() -> None:
    result = _doc(len(LINES) - 1)
    result["visited_vertices"] += 1
    with pytest.raises(ReplayError, match="^trace: the summary differs in visited_vertices$"):
        replay(_with(len(LINES) - 1, result))


def test_the_header_must_name_the_map_or_be_given_one() -> None:
    header = dict(_doc(0), map_source="")
    with pytest.raises(ReplayError, match="the map is not named in the header; pass search_map="):
        replay(_with(0, header))
    assert replay(_with(0, header), search_map=FIG1).paths == RUN.paths


def test_a_header_naming_a_map_file(tmp_path) -> None:
    from trisearch.maps.geojson import dump_geojson

    path = tmp_path / "fig1.geojson"
    dump_geojson(FIG1, path)
    assert replay(_with(0, dict(_doc(0), map_source=str(path)))).paths == RUN.paths


def test_a_header_with_bad_faults() -> None:
    header = dict(_doc(0), faults={"failures": [[0, 1, "explode"]]})
    with pytest.raises(ReplayError, match="mode must be one of vanish, stay, got 'explode'"):
        replay(_with(0, header))


@pytest.mark.parametrize("lines,error", [([], "trace: the first line must be a header"),
                                          (['{"type": "loop", "loop": 0}'],
                                           "trace: the first line must be a header")])
def test_a_trace_without_a_header(lines, error) -> None:
    with pytest.raises(ReplayError, match=f"^{error}$"):
        read_trace(lines)


def test_a_trace_of_another_version() -> None:
    with pytest.raises(ReplayError, match=r"^trace: version 999, expected \d+$"):
        read_trace(_with(0, dict(_doc(0), version=999)))


def test_a_kernel_trace_replays_on_positions_and_summary() -> None:
    lines = _kernel_lines()
    assert replay(lines).paths == RUN.paths
    moved = json.loads(lines[2])
    moved["positions"][0][0] += 1
    with pytest.raises(ReplayError, match=r"^trace: loop 1: the reference engine stands at "):
        replay(_with(2, moved, lines))
    with pytest.raises(ReplayError, match="^trace: ends after 2 loops but the search goes on$"):
        replay([*lines[:3], lines[-1]])
    last = json.loads(lines[-2])
    more = [*lines[:-1], json.dumps(dict(last, loop=last["loop"] + 1)), lines[-1]]
    n = len(RUN.records)
    with pytest.raises(ReplayError, match=rf"^trace: {n + 1} loop lines, the reference "
                                          rf"stopped after {n}$"):
        replay(more)
    result = json.loads(lines[-1])
    result["loops"] += 1
    with pytest.raises(ReplayError, match="^trace: the summary differs in loops$"):
        replay(_with(len(lines) - 1, result, lines))


@pytest.mark.parametrize("a,b,close", [
    (1.0, 1.0 + 5e-7, True), (1.0, 1.0 + 2e-6, False), (1, 1.0, True), ("x", 1.0, False),
    (None, 0.5, False), ([1.0, [2.0]], [1.0, [2.0000001]], True), ([1.0], [1.0, 2.0], False),
    ({"a": 1.0}, {"a": 1.0000001}, True), ({"a": 1.0}, {"b": 1.0}, False), ("s", "s", True),
    ([1, 2], (1, 2), False),
])
def test_kernel_summaries_compare_numbers_to_1e_6(a, b, close) -> None:
    assert _close_json(a, b) is close


def test_an_interrupted_write_leaves_no_temporary_file(tmp_path) -> None:
    """The rename onto a directory fails: the error is raised and no .tmp file stays."""
    target = tmp_path / "trace.jsonl"
    target.mkdir()
    with pytest.raises(OSError):
        write_lines(["{}"], target)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trace.jsonl"]
    write_lines(["{}"], tmp_path / "ok.jsonl")
    assert (tmp_path / "ok.jsonl").read_text() == "{}\n"
    assert oct((tmp_path / "ok.jsonl").stat().st_mode & 0o777) == oct(0o666 & ~_umask())


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
