"""The Theorem 3.1 trap hunt (issue 10): its maps, its reading of Ass. 2.2, a fast subset."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

from trisearch.algorithm import World
from trisearch.grid import NEIGHBOUR_OFFSETS
from trisearch.markov import chain_from_engine
from trisearch.markov.analysis import reachability
from trisearch.markov.hunt import (
    FAMILIES,
    HuntCase,
    HuntRecord,
    _polyhexes,
    graph_map,
    hunt,
    hunt_case,
    near_corner,
)
from trisearch.params import Params

pytestmark = pytest.mark.spec("Theorem 3.1")

ROOT = Path(__file__).resolve().parent.parent


def _bench():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("trap_hunt", ROOT / "benchmarks" /
                                                  "trap_hunt.py")
    mod = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    sys.modules["trap_hunt"] = mod
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


def test_fixed_polyhex_counts_are_the_known_ones() -> None:
    # OEIS A001207 (fixed polyhexes = connected vertex sets of the triangular lattice)
    assert [len(_polyhexes(n)) for n in range(1, 6)] == [1, 3, 11, 44, 186]


@pytest.mark.parametrize("family", [f for f, _ in FAMILIES])
def test_every_family_map_is_exactly_its_lattice_graph(family: str) -> None:
    builders = dict(FAMILIES)
    maps = builders[family](4 if family == "polyhex" else 16)
    assert maps
    for name, vs in maps[:: max(1, len(maps) // 12)]:
        world = World.build(graph_map(vs, name), Params())
        inside = set(vs)
        assert set(world.V_a) == inside, name
        for v in vs:
            want = tuple((v[0] + d[0], v[1] + d[1]) for d in NEIGHBOUR_OFFSETS
                         if (v[0] + d[0], v[1] + d[1]) in inside)
            assert world.adjacency[v] == want, (name, v)


def test_near_a_corner_reading() -> None:
    w = World.build(graph_map([(i, j) for i in range(4) for j in range(3)], "block"),
                    Params())
    # (0, 0) has 2 accessible neighbours (a 60-degree corner); (1, 1) is inner (6)
    assert near_corner(w, [(0, 0), (1, 0)])
    assert not near_corner(w, [(1, 1), (2, 1)])  # no corner vertex among them
    assert not near_corner(w, [(0, 0), (2, 0)])  # not side by side
    assert near_corner(w, [(0, 0)])


def test_small_hunt_covers_every_start_and_finds_no_trap() -> None:
    recs = hunt(["path", "ring"], size=6, robots=(2,), situations=(1, 2), budgets=(10, None))
    starts = {(r.case.map_name, r.case.starts) for r in recs}
    # paths 2..6: C(n, 2) start sets each; ring 2x1 (6 vertices): C(6, 2)
    assert len(starts) == sum(n * (n - 1) // 2 for n in range(3, 7)) + 15
    assert len(recs) == 4 * len(starts)
    assert all(r.states >= 1 and not r.refused for r in recs)
    assert sum(r.trap_states for r in recs) == 0


def test_hunt_case_sees_a_trap_when_one_is_there() -> None:
    # The hand-made head-on state (tests/test_markov.py::head_on) as the start of a chain:
    # the hunt's detector (reachability) and the report (trap_details, with Storm) see it.
    from trisearch.markov.examples import head_on_meeting

    chain = chain_from_engine(head_on_meeting("s3"))
    case = HuntCase("path", "path-9", tuple((i, 0) for i in range(9)), 2, ((3, 0), (4, 0)), 2,
                    10, False)
    rec = HuntRecord(case, chain.n_states, chain.n_transitions,
                     int((~reachability(chain)).sum()), 0.0, "", chain)
    details = _bench().trap_details(rec)
    assert details["trap_states"] == 1 and details["absorption_probability"] == 0.0
    assert details["storm"]["absorption_probability"] == 0.0  # type: ignore[index]
    # while the same two robots from their real start reach absorption
    real = hunt_case(case, Params())
    assert real.states > 1 and real.trap_states == 0


def test_benchmark_quick_run_writes_its_table(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "hunt.json"
    rc = _bench().main(["--quick", "--families", "path", "--size", "5", "--robots", "2",
                        "--out", str(out)])
    printed = capsys.readouterr().out
    assert rc == 0 and "total: 3 maps" in printed  # path-3..5 (2 robots need 3+)
    data = json.loads(out.read_text())
    assert data["generator"] == "benchmarks/trap_hunt.py" and data["traps"] == []
    assert data["totals"]["trap_chains"] == 0
    assert sum(r["chains"] for r in data["coverage"]) == data["totals"]["chains"]
    assert sum(r["states"] for r in data["coverage"]) == data["totals"]["states"] > 0
    mine = tmp_path / "notes.json"
    mine.write_text("{}")
    with pytest.raises(SystemExit, match="refusing"):
        _bench().main(["--quick", "--families", "path", "--size", "3", "--robots", "2",
                       "--out", str(mine)])
    assert mine.read_text() == "{}"


def test_ring_of_rooms_satisfies_the_assumptions() -> None:
    from hypothesis import given, settings

    from properties.test_trap_hunt import ring_of_rooms
    from trisearch.assumptions import check_all

    seen = []

    @settings(max_examples=3, database=None)
    @given(ring_of_rooms())
    def check(env) -> None:  # type: ignore[no-untyped-def]
        results = check_all(env.search_map, env.params)
        assert {r.id for r in results} >= {f"2.{n}" for n in range(1, 9)}
        bad = [r.id for r in results if not r.holds]
        assert not bad, bad
        assert len(env.search_map.obstacles) == 1  # the cycle encloses one obstacle
        seen.append(env)

    check()
    assert seen
