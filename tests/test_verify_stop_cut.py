"""The stop cut (verify/stop_cut.py) on hand-made runs of path-5-two (issue 27): named with
the targets it hides (situation I), none when no robot works or nothing is cut, and the
kernel's paths (a method) read like the reference's (a list)."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from trisearch.algorithm.world import World
from trisearch.markov.examples import example
from trisearch.verify.stop_cut import StopCut, stop_cut


def _world(targets: tuple = ()) -> World:
    smap, params = example("path-5-two")  # V_a = (0, 0) ... (4, 0), a path
    return World.build(smap.with_(targets=targets), params, robots=2)


def _run(ends: list, failed: list, situation: int = 2, method: bool = False) -> SimpleNamespace:
    paths = [[(2, 0), v] for v in ends]
    return SimpleNamespace(fault_report={"failed": failed, "working_at_end": 0},
                           paths=(lambda: paths) if method else paths, robots=len(ends),
                           situation=situation)


@pytest.mark.parametrize("method", [False, True])
def test_a_robot_stopped_on_the_second_vertex_cuts_off_the_first(method: bool) -> None:
    cut = stop_cut(_world(), _run([(1, 0), (3, 0)], [[0, 4, "stay"]], method=method))
    assert cut == StopCut(((1, 0),), 2, frozenset({(0, 0)}), ())
    assert cut.text() == ("robots stopped at (1, 0) split V_a into 2 part(s); 1 vertex(es) "
                          "lie where no working robot is (e.g. (0, 0))")
    assert (cut.broken().measured, cut.broken().required) == (1, 0)


def test_situation_1_names_the_targets_detectable_from_no_working_part() -> None:
    """A target at the first vertex: in situation I it is out of reach too."""
    world = _world(targets=((0.0, 0.0),))
    assert 0 in world.detects[(0, 0)] and all(0 not in world.detects[v]
                                              for v in ((2, 0), (3, 0), (4, 0)))
    cut = stop_cut(world, _run([(1, 0), (3, 0)], [[0, 4, "stay"]], situation=1))
    assert cut.targets == (0,) and cut.behind == frozenset({(0, 0)})
    assert cut.text().endswith("(e.g. (0, 0)); target(s) [0] detectable from no working part")
    assert cut.broken().measured == 2
    assert stop_cut(world, _run([(1, 0), (3, 0)], [[0, 4, "stay"]], situation=2)).targets == ()


def test_parts_that_all_hold_a_working_robot() -> None:
    """Robot 0 stops on the second vertex with a working robot on each side: V_a - S is not
    connected (2 parts, so not promised), but no vertex lies out of every working robot's
    reach."""
    cut = stop_cut(_world(), _run([(1, 0), (0, 0), (3, 0)], [[0, 4, "stay"]]))
    assert cut == StopCut(((1, 0),), 2, frozenset(), ())
    assert cut.text() == ("robots stopped at (1, 0) split V_a into 2 part(s); 0 vertex(es) "
                          "lie where no working robot is")


@pytest.mark.parametrize("ends,failed", [
    ([(1, 0), (3, 0)], [[0, 4, "stay"], [1, 5, "stay"]]),   # no robot works
    ([(1, 0), (3, 0)], [[0, 4, "vanish"]]),                  # nobody stays
    ([(0, 0), (3, 0)], [[0, 4, "stay"]]),                    # stopped at an end: one part
    ([(1, 0), (3, 0)], []),                                  # no faults
])
def test_no_cut(ends, failed) -> None:
    assert stop_cut(_world(), _run(ends, failed)) is None
