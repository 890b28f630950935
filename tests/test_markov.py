"""The exact chain of Theorem 3.1 (issue 5): known answers by hand, Monte Carlo, Storm, CLI."""

from __future__ import annotations

import argparse
import json
import math
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from trisearch.algorithm import Engine, World, simulate
from trisearch.cli import markov as cli_markov
from trisearch.cli.main import _Parser
from trisearch.errors import InputError
from trisearch.markov import (
    StateCodec,
    StateSpaceTooLarge,
    StormUnavailable,
    analyse,
    build_chain,
    chain_from_engine,
    example,
    fundamental_matrix,
    loop_distribution,
    storm_check,
    to_drn,
)
from trisearch.markov.analysis import trap_report
from trisearch.markov.examples import head_on_meeting, path_map
from trisearch.markov.states import template
from trisearch.params import Params

pytestmark = pytest.mark.spec("Theorem 3.1 chain", "Theorem 3.1 absorption")


def exact(name: str, robots: int, algorithm: str, situation: int):  # type: ignore[no-untyped-def]
    m, p = example(name)
    chain = build_chain(m, p, robots=robots, algorithm=algorithm, situation=situation)
    return chain, analyse(chain)


# -- known answers, derived by hand ---------------------------------------------------------
# Notation: vertices of a path are 0, 1, 2, ... along the x axis (a = 1 m); T = number of
# loops until the stop rule holds (RunResult.loops).  r_c = 2.05: robots two vertices apart
# talk, three apart do not; r_so = 1.3: only adjacent robots are robot obstacles.

def test_path3_one_robot_from_an_end_situation_2() -> None:
    # Start at 0: visited {0}, frontier {1}.  Loop 0: the only neighbour 1 is unvisited -> 1.
    # Loop 1: at 1, V_u = {2} -> 2.  Loop 2: frontier empty, eq. (3) stops.  T = 2 surely.
    for alg in ("s1", "s2", "s3"):
        chain, a = exact("path-3", 1, alg, 2)
        assert (chain.n_states, chain.n_absorbing) == (3, 1)
        assert a.expected_loops == 2.0 and a.variance == 0.0
        assert a.cdf.tolist() == [0.0, 0.0, 1.0]


def test_path4_one_robot_s1_situation_2_random_walk() -> None:
    # Start at 1 of 0-1-2-3.  Loop 0: V_u = {0, 2}, each w.p. 1/2.
    #  (a) 0: then 1 (only neighbour, visited), 2 (unvisited), 3 (unvisited): stop at 3, T = 4.
    #  (b) 2, then 3 (unvisited; 1 is visited): at 3 at T = 2 with only 0 unvisited.  From 3
    #      S1 walks on visited vertices: 3 -> 2, then from 2 to 1 or 3 w.p. 1/2; from 1 the
    #      unvisited 0 is taken at once.  So the time H from 3 to 0 is 3 + 2F with F the
    #      number of returns to 3, geometric: P(F = f) = 2^-(f+1), E F = 1, Var F = 2:
    #      E H = 5, Var H = 4 Var F = 8, and T = 2 + H: mean 7, variance 8.
    # E T = (4 + 7)/2 = 5.5;  Var T = E Var + Var E = (0 + 8)/2 + 1.5^2 = 6.25.
    # The law: T = 4 w.p. 1/2, else T = 5 + 2F: P(T <= 4) = 1/2, P(T <= 5) = P(T <= 6) = 3/4,
    # P(T <= 7) = 7/8.
    chain, a = exact("path-4", 1, "s1", 2)
    assert a.absorbing_with_probability_1 and a.absorption_probability == 1.0
    assert a.expected_loops == pytest.approx(5.5, abs=1e-12)
    assert a.variance == pytest.approx(6.25, abs=1e-9)
    assert a.cdf[3] == 0.0 and a.cdf[4] == pytest.approx(0.5)
    assert a.cdf[5] == pytest.approx(0.75) and a.cdf[6] == pytest.approx(0.75)
    assert a.cdf[7] == pytest.approx(0.875)
    # S3 replaces the walk by the BFS route 3 -> 2 -> 1 -> 0: branch (b) takes 2 + 3 = 5 loops.
    # E T = (4 + 5)/2 = 4.5, Var T = 0.25.
    _, b = exact("path-4", 1, "s3", 2)
    assert b.expected_loops == pytest.approx(4.5) and b.variance == pytest.approx(0.25)


def test_path5_one_robot_target_at_the_far_end_situation_1() -> None:
    # Path 0..4, start 1, one target at x = 4.4: within r_st = 1.3 of vertex 4 only (3 is 1.4
    # away).  Loop 0: to 0 or 2 w.p. 1/2.  (a) 2, 3, 4: detected at the start of loop 3,
    # T = 3.  (b) 0, back to 1 (S1: c_v; S3: the BFS route 1 -> 2), 2, 3, 4: T = 5.
    # E T = 4, Var T = 1, for S1, S2 and S3 alike.
    for alg in ("s1", "s2", "s3"):
        chain, a = exact("path-5-target", 1, alg, 1)
        assert a.expected_loops == pytest.approx(4.0) and a.variance == pytest.approx(1.0)
        assert a.success_probability == pytest.approx(1.0)
        assert set(a.stop_reasons) == {"targets"}


def test_path5_two_robots_s1_situation_2() -> None:
    # Path 0..4, robot A at 1, robot B at 3 (two apart: they talk, neither senses the other).
    # Loop 0: both know {1, 3}; B chooses first (larger x), S1 uniform over V_u = {4, 2}.
    #  B -> 4: A chooses in {0, 2} (unvisited); either way T = 3 (checked by stepping the
    #     loop by hand: A at 0 walks back to 1, B back to 3, then B takes 2; or A at 2, B
    #     walks 3, A walks 1 then 0).
    #  B -> 2: A can only take 0.  Loop 1: A at 0, B at 2, both know {0,1,2,3}, 4 unvisited.
    #     B picks 3 or 1 w.p. 1/2: 3 -> then 4, two loops; 1 -> A is stuck at 0, B goes back
    #     to 2 (two loops) and the same state recurs.  So T = 1 + 2G, G geometric(1/2) on
    #     {1, 2, ...}: mean 5, variance 4 Var G = 8.
    # E T = (3 + 5)/2 = 4;  Var T = (0 + 8)/2 + 1^2 = 5.
    chain, a = exact("path-5-two", 2, "s1", 2)
    assert a.expected_loops == pytest.approx(4.0) and a.variance == pytest.approx(5.0)
    # S2/S3: B's repulsion (Def. 2.3) from A at 1 picks 4 (farther); A, repelled by B's
    # choice 4, picks 0; then both walk in and B takes 2: T = 3 surely.
    for alg in ("s2", "s3"):
        _, b = exact("path-5-two", 2, alg, 2)
        assert b.expected_loops == pytest.approx(3.0) and b.variance == pytest.approx(0.0)


def test_situation_1_without_targets_is_absorbing_at_the_start() -> None:
    chain = build_chain(path_map(3), robots=1, situation=1)
    a = analyse(chain)
    assert chain.n_states == 1 and chain.stop == ["targets"]
    assert a.expected_loops == 0.0 and a.cdf.tolist() == [1.0]


# -- the chain is the engine's ----------------------------------------------------------------
def test_one_loop_outcomes_are_the_engine_choice_combinations() -> None:
    m, p = example("path-4")
    eng = Engine(World.build(m, p), robots=1, situation=2, variant="s1")
    stop, leaves = loop_distribution(eng)
    assert stop is None and sorted(d for _, d in leaves) == [2, 2]
    assert sorted(e.robots[0].position for e, _ in leaves) == [(0, 0), (2, 0)]
    assert eng.loop == 0 and eng.robots[0].position == (1, 0)  # not changed


@pytest.mark.parametrize("name,robots,alg,sit", [("room", 2, "s1", 2), ("room-6x3", 1, "s3", 1),
                                                 ("hexagon", 2, "s2", 2)])
def test_rows_are_exact_distributions(name: str, robots: int, alg: str, sit: int) -> None:
    chain, _ = exact(name, robots, alg, sit)
    for s in range(chain.n_states):
        row = chain.row(s)
        assert sum(p for _, p in row) == 1 and all(p > 0 for _, p in row)
        if chain.stop[s] is not None:
            assert row == [(s, Fraction(1))]
    assert np.allclose(np.asarray(chain.matrix().sum(axis=1)).ravel(), 1.0)


def test_every_simulated_loop_is_a_transition_of_the_chain() -> None:
    m, p = example("room")
    world = World.build(m, p)
    chain = build_chain(world, robots=2, algorithm="s1", situation=2)
    index = {k: i for i, k in enumerate(chain.states)}
    edges = set(chain.edges())
    for seed in range(30):
        eng = Engine(world, robots=2, situation=2, variant="s1", seed=seed)
        codec = StateCodec(template(eng))
        s = index[codec.key(eng)]
        assert s == 0
        while True:
            eng.step()
            if eng.finished:
                assert chain.stop[s] is not None
                break
            t = index[codec.key(eng)]
            assert (s, t) in edges
            s = t


def test_symmetry_lumping_keeps_the_answers() -> None:
    m, p = example("room")
    for alg in ("s1", "s3"):
        a = analyse(build_chain(m, p, robots=3, algorithm=alg, situation=2, symmetry=True))
        b = analyse(build_chain(m, p, robots=3, algorithm=alg, situation=2, symmetry=False))
        assert a.n_states <= b.n_states
        assert a.expected_loops == pytest.approx(b.expected_loops, rel=1e-12)
        assert a.variance == pytest.approx(b.variance, rel=1e-9, abs=1e-12)


def test_fundamental_matrix_rows_sum_to_expected_loops() -> None:
    chain, a = exact("path-4", 1, "s1", 2)
    N, trans = fundamental_matrix(chain)
    assert np.allclose(N.sum(axis=1), a.expected_per_state[trans])
    assert (np.diag(N) >= 1 - 1e-12).all()
    assert N.sum(axis=1)[0] == pytest.approx(5.5)


def test_bfs_budget_states_carry_the_unfinished_search() -> None:
    m, p = example("room-6x3")
    free = analyse(build_chain(m, p, robots=1, algorithm="s3", situation=1))
    chain = build_chain(m, p.replace(max_bfs_checks=2), robots=1, algorithm="s3", situation=1)
    a = analyse(chain)
    assert a.absorbing_with_probability_1
    assert any(rk[3] is not None for key in chain.states for rk in key[0])
    assert a.expected_loops > free.expected_loops  # waiting for the route costs loops


def test_undetectable_target_is_absorbed_but_not_a_success() -> None:
    # r_st = 0.1 breaks Ass. 2.6 on purpose: the target at (1.5, 0.3) is never detected.
    m = path_map(4, targets=[(1.5, 0.3)])
    a = analyse(build_chain(m, Params(r_st=0.1), robots=1, algorithm="s3", situation=1))
    assert a.absorption_probability == 1.0 and a.success_probability == 0.0
    assert set(a.stop_reasons) == {"undetectable"}


# -- Monte Carlo agreement ------------------------------------------------------------------
@pytest.mark.parametrize("name,robots,alg,sit", [("room", 1, "s1", 2), ("room-6x3", 1, "s3", 1),
                                                 ("room", 2, "s1", 2)])
def test_monte_carlo_mean_within_four_standard_errors(name: str, robots: int, alg: str,
                                                      sit: int) -> None:
    m, p = example(name)
    world = World.build(m, p)
    a = analyse(build_chain(world, robots=robots, algorithm=alg, situation=sit))
    runs = 2000
    loops = np.array([simulate(None, world=world, algorithm=alg, robots=robots, situation=sit,
                               seed=seed).loops for seed in range(runs)])
    se = math.sqrt(a.variance / runs)
    assert abs(loops.mean() - a.expected_loops) < 4 * se, (loops.mean(), a.expected_loops, se)
    assert loops.var(ddof=1) == pytest.approx(a.variance, rel=0.25)
    # the whole law: Kolmogorov distance under the 0.1% critical value 1.95/sqrt(n)
    emp = np.array([(loops <= k).mean() for k in range(a.cdf.size)])
    assert np.max(np.abs(emp - a.cdf)) < 1.95 / math.sqrt(runs)


# -- traps: the literal head-on wait ---------------------------------------------------------
def head_on(variant: str) -> Engine:
    """Robots at 3 and 4 of a 9-vertex corridor, both knowing 1..7 and each on a route through
    the other (tests/test_engine_run.py::_head_on): the hand-made head-on meeting."""
    return head_on_meeting(variant)


def test_literal_head_on_is_a_trap_and_fixed_s3_escapes() -> None:
    chain = chain_from_engine(head_on("s3"))
    a = analyse(chain)
    assert not a.absorbing_with_probability_1
    assert chain.n_states == 1 and a.trap_classes == [[0]]
    assert a.absorption_probability == 0.0 and math.isinf(a.expected_loops)
    [rep] = trap_report(chain, a)
    assert rep["self_loop_probability"] == 1.0 and rep["loops_from_start"] == 0
    robots = rep["description"]["robots"]  # type: ignore[index]
    assert sorted(r["position"] for r in robots) == [[3, 0], [4, 0]]
    assert all(r["flag"] == 1 and r["route"] for r in robots)
    fixed = analyse(chain_from_engine(head_on("s3-replan")))
    assert fixed.absorbing_with_probability_1 and fixed.absorption_probability == 1.0


# -- limits ---------------------------------------------------------------------------------
def test_too_many_states_is_refused() -> None:
    m, p = example("room-6x3")
    with pytest.raises(StateSpaceTooLarge, match="more than 100 states"):
        build_chain(m, p, robots=1, algorithm="s3", situation=2, max_states=100)
    with pytest.raises(StateSpaceTooLarge, match="passed 0 s"):
        build_chain(m, p, robots=1, algorithm="s3", situation=2, max_seconds=0.0)
    with pytest.raises(InputError, match="max_states"):
        build_chain(m, p, robots=1, max_states=0)


# -- Storm -----------------------------------------------------------------------------------
def test_drn_text() -> None:
    chain, _ = exact("path-4", 1, "s1", 2)
    text = to_drn(chain)
    assert text.startswith("// trisearch") and "@type: DTMC" in text
    assert text.count("\nstate ") == chain.n_states
    assert "state 0 [1] init" in text and "1/2" in text
    assert sum(1 for ln in text.splitlines() if " absorbed" in ln) == chain.n_absorbing


def test_storm_missing_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    chain, _ = exact("path-3", 1, "s1", 2)
    monkeypatch.setitem(sys.modules, "stormpy", None)
    with pytest.raises(StormUnavailable, match="pip install stormpy"):
        storm_check(chain)


@pytest.mark.parametrize("name,robots,alg,sit", [("path-4", 1, "s1", 2),
                                                 ("path-5-two", 2, "s1", 2),
                                                 ("room-6x3", 1, "s3", 1), ("room", 3, "s1", 2)])
def test_storm_agrees(name: str, robots: int, alg: str, sit: int) -> None:
    chain, a = exact(name, robots, alg, sit)
    s = storm_check(chain, ks=(1, 3, 6))
    assert s.states == chain.n_states and s.transitions == chain.n_transitions
    assert s.absorption_probability == pytest.approx(1.0, abs=1e-12)
    assert s.expected_loops == pytest.approx(a.expected_loops, rel=1e-6)
    for k, v in s.cdf.items():
        assert v == pytest.approx(a.cdf[min(k, a.cdf.size - 1)], abs=1e-9)


def test_storm_sees_the_trap() -> None:
    s = storm_check(chain_from_engine(head_on("s3")))
    assert s.absorption_probability == 0.0 and math.isinf(s.expected_loops)


# -- CLI -------------------------------------------------------------------------------------
def cli(argv: list[str]) -> tuple[int, argparse.Namespace]:
    parser = _Parser(prog="trisearch")
    cli_markov.register(parser.add_subparsers(dest="command", parser_class=_Parser))
    args = parser.parse_args(["markov", *argv])
    return args.func(args), args


def test_cli_prints_ours_and_storm_side_by_side(capsys: pytest.CaptureFixture[str]) -> None:
    rc, _ = cli(["--example", "path-4", "--robots", "1", "--algorithm", "s1",
                 "--situation", "2"])
    out = capsys.readouterr().out
    assert rc == 0
    assert "states: 10" in out and "absorbing states: 2" in out
    assert "ours" in out and "Storm" in out and "Storm agrees" in out and ": yes" in out
    assert "E[loops]" in out and "5.5" in out and "Var[loops]" in out and "6.25" in out
    assert "time: exploration" in out


def test_cli_json(capsys: pytest.CaptureFixture[str]) -> None:
    rc, _ = cli(["--example", "path-5-two", "--robots", "2", "--algorithm", "s1",
                 "--situation", "2", "--json"])
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and d["agree"] and d["ours"]["expected_loops"] == pytest.approx(4.0)
    assert d["storm"]["expected_loops"] == pytest.approx(4.0, rel=1e-6)
    assert d["relative_difference"]["expected_loops"] < 1e-6


def test_cli_refuses_a_large_state_space() -> None:
    with pytest.raises(StateSpaceTooLarge, match="more than 50 states"):
        cli(["--example", "room-6x3", "--robots", "1", "--situation", "2", "--max-states",
             "50", "--no-storm"])
    with pytest.raises(SystemExit):  # the shared --robots parser refuses 0 (exit 2)
        cli(["--example", "path-3", "--robots", "0"])
    with pytest.raises(InputError, match="only one of"):
        cli(["--example", "path-3", "--builtin", "paper-fig1"])


def test_cli_map_file_and_drn(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:  # type: ignore[no-untyped-def]
    f = tmp_path / "p.wkt"
    f.write_text("area POLYGON ((-0.5 -0.5, 3.5 -0.5, 3.5 0.5, -0.5 0.5, -0.5 -0.5))\n"
                 "start POINT (1 0)\n")
    drn = tmp_path / "c.drn"
    rc, _ = cli([str(f), "--robots", "1", "--algorithm", "s1", "--situation", "2", "--no-storm",
                 "--drn", str(drn)])
    out = capsys.readouterr().out
    assert rc == 0 and "5.5" in out and drn.read_text().startswith("// trisearch")


def test_cli_trap_exit_status(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:  # type: ignore[no-untyped-def]
    # an undetectable target is absorbed (no trap): exit 0; success probability 0 is printed
    f = tmp_path / "u.wkt"
    f.write_text("area POLYGON ((-0.5 -0.5, 3.5 -0.5, 3.5 0.5, -0.5 0.5, -0.5 -0.5))\n"
                 "start POINT (0 0)\ntarget POINT (1.5 0.3)\n")
    rc, _ = cli([str(f), "--robots", "1", "--situation", "1", "--no-storm", "--r-st", "0.1"])
    out = capsys.readouterr().out
    assert rc == 0 and "undetectable 1" in out


# -- issue 10: known answers of the paper's s3 (eq. (1) waits, random BFS ties, budget) ------
def test_s3_path4_known_answer_with_default_and_tiny_budget() -> None:
    """Path 0-1-2-3, one robot at 1, situation II, the paper's ``s3``.

    Default budget (10 checks per loop, never reached on 4 vertices).  Loop 0: V_u = {0, 2},
    each w.p. 1/2.  (a) 0: at 0 nothing unvisited is adjacent; the BFS expands 1 (breadth 1,
    known visited, no check) and checks 2 (unvisited): route (1, 2); loops 1, 2 walk it, loop 3
    takes 3 (V_u), loop 4 stops: T = 4.  (b) 2, then 3 (V_u) at T = 2; the BFS expands 2,
    checks 1 and 0: route (2, 1, 0), three loops, stop at T = 5.  E T = 4.5, Var T = 1/4.

    Budget 1 check per loop (an integer budget: no movement-phase checks; Def. 2.4: the route
    is not complete, the robot stays and goes on searching next loop).  (a) at 0: loop 1
    checks 2 (one check): route (1, 2) at once, as with the default: T = 4.  (b) at 3 after
    loop 1: loop 2 checks 1 (visited; stay), loop 3 checks 0 and steps to 2, loops 4, 5 reach
    0, stop: T = 6.  E T = 5, Var T = 1.  The chain, Storm and the hand derivation agree.
    (Before the paper's breadth counting, breadth 1 cost a check: E T = 6.)
    """
    m, p = example("path-4")
    for params, mean, var, law in ((p, 4.5, 0.25, {3: 0.0, 4: 0.5, 5: 1.0}),
                                   (p.replace(max_bfs_checks=1), 5.0, 1.0,
                                    {3: 0.0, 4: 0.5, 5: 0.5, 6: 1.0})):
        chain = build_chain(m, params, robots=1, algorithm="s3", situation=2)
        a = analyse(chain)
        assert a.absorbing_with_probability_1
        assert a.expected_loops == pytest.approx(mean, abs=1e-12)
        assert a.variance == pytest.approx(var, abs=1e-9)
        s = storm_check(chain, ks=tuple(law))
        assert s.absorption_probability == pytest.approx(1.0, abs=1e-12)
        assert s.expected_loops == pytest.approx(mean, rel=1e-9)
        for k, v in law.items():
            assert a.cdf[min(k, a.cdf.size - 1)] == pytest.approx(v, abs=1e-12)
            assert s.cdf[k] == pytest.approx(v, abs=1e-9)


def _path7_two() -> World:
    return World.build(path_map(7, starts=(1.0, 5.0), name="path-7-two"), Params())


def test_s3_two_robots_random_bfs_tie_known_answer() -> None:
    """Path 0..6, robot A at 1, robot B at 5 (4 apart: no communication), situation II.

    r_c = 2.05 (robots two apart talk), r_so = 1.3 (only adjacent robots block).  Loop 0:
    A -> 0 or 2, B -> 4 or 6, independently, each 1/2 (V_u, no repulsion).
    (0, 6): both BFS inwards, routes (1, 2) and (5, 4); at loop 3 they are at 2 and 4, talk,
      only 3 is unvisited: B (larger x) takes it, A finds nothing reachable through its free
      neighbour 1 and stays (branch ``no_route``); loop 4 stops.  T = 4.
    (0, 4): A plans (1, 2), B takes 3; loop 2 A (flag 1, first) takes 2, B is left only 4
      and plans (4, 5, 6); A then plans (3, 4, 5, 6) behind B; B reaches 6 at loop 4, the
      stop is seen at loop 5.  T = 5.
    (2, 6): the mirror image with roles exchanged, T = 5.
    (2, 4): they talk; B takes 3, A plans (1, 0); loop 2 A takes 0 while B at 3, surrounded
      by visited vertices, finds the unvisited 0 and 6 both at breadth 3: the random BFS tie
      (§3.2).  Route to 6: B walks 4, 5, 6 while A, out of range, walks back towards 6; at
      loop 6 they are two apart, merge maps and stop: T = 6.  Route to 0: at loop 3 B sees
      0 visited (A is there), replans to 6 and walks 3, 4, 5, 6: T = 7.  Each w.p. 1/2.
    E T = (4 + 5 + 5 + (6 + 7)/2)/4 = 41/8 = 5.125; E T^2 = 16/4 + 36/8 + 49/8 + 25/2 =
    27.125, Var T = 27.125 - 5.125^2 = 55/64 = 0.859375.  With first (lattice-order) ties,
    B always takes 6: E T = 5, Var T = 1/2.  Replanning instead of waiting changes nothing
    here (A's ``no_route`` stay would become a step to its visited neighbour 1): 41/8 too.
    """
    world = _path7_two()
    law = {3: 0.0, 4: 0.25, 5: 0.75, 6: 0.875, 7: 1.0}
    chain = build_chain(world, robots=2, algorithm="s3", situation=2)
    a = analyse(chain)
    assert a.absorbing_with_probability_1
    assert a.expected_loops == pytest.approx(41 / 8, abs=1e-12)
    assert a.variance == pytest.approx(55 / 64, abs=1e-9)
    s = storm_check(chain, ks=tuple(law))
    assert s.expected_loops == pytest.approx(41 / 8, rel=1e-9)
    for k, v in law.items():
        assert a.cdf[min(k, a.cdf.size - 1)] == pytest.approx(v, abs=1e-12)
        assert s.cdf[k] == pytest.approx(v, abs=1e-9)
    first = analyse(build_chain(world, robots=2, algorithm="s3-first-tie", situation=2))
    assert first.expected_loops == pytest.approx(5.0) and first.variance == pytest.approx(0.5)
    replan = analyse(build_chain(world, robots=2, algorithm="s3-replan", situation=2))
    assert replan.expected_loops == pytest.approx(41 / 8)
    # the simulator (seeded draws, trisearch.draws) reaches every value of T of the law
    takes = set()
    for seed in range(40):
        r = simulate(None, world=world, algorithm="s3", robots=2, situation=2, seed=seed)
        takes.add(r.loops)
    assert takes == {4, 5, 6, 7}


def test_the_s3_replan_livelock_does_not_survive_the_papers_breadth_counting() -> None:
    """The finding of the corridor property: two rooms and a one-lane corridor, 2 robots,
    situation II (reports/counterexamples/markov-s3-replan-livelock).  With breadth 1 counted
    as checks (our first versions' budget rule) s3-replan had reachable closed classes that
    never absorb, P(absorbed) = 0.9913: the robots kept changing each other's free first
    steps, so their budgeted searches restarted for ever.  With the paper's counting (breadth 1
    is known visited, §3.2) a search here fits the budget: s3-replan, s3 and the old budget
    rule s3-choose-budget all absorb with probability 1, for every budget down to one check;
    Storm agrees.  The old rule, rebuilt as a variant, still has the three closed classes."""
    import shapely.wkt

    from trisearch.maps.model import SearchMap

    d = json.loads((Path(__file__).resolve().parent.parent / "reports" / "counterexamples"
                    / "markov-s3-replan-livelock" / "chain.json").read_text())
    m = SearchMap(area=shapely.wkt.loads(d["area"]), starts=tuple(map(tuple, d["starts"])),
                  grid_origin=tuple(d["grid_origin"]))
    from trisearch.algorithm.variants import Variant

    old_rule = Variant("s3-replan+choose-budget", head_on="replan", move_search=False,
                       breadth_one_checks=True)
    trap = build_chain(m, Params.from_mapping(d["params"]), robots=2, algorithm=old_rule,
                       situation=2)
    a = analyse(trap, distribution=False)
    assert len(a.trap_classes) == 3 and 0.98 < a.absorption_probability < 1 - 1e-6
    assert abs(storm_check(trap).absorption_probability - a.absorption_probability) < 1e-9
    for alg, budget in (("s3-replan", "auto"), ("s3-replan", 1), ("s3", "auto"),
                        ("s3-choose-budget", "auto"), ("s3-replan", "none")):
        q = Params.from_mapping({**d["params"], "max_bfs_checks": budget})
        chain = build_chain(m, q, robots=2, algorithm=alg, situation=2)
        b = analyse(chain, distribution=False)
        assert not b.trap_classes and b.absorption_probability == pytest.approx(1.0, abs=1e-12)
    assert storm_check(chain).absorption_probability == pytest.approx(1.0, abs=1e-9)


def _found_before(chain, s: int) -> int:  # type: ignore[no-untyped-def]
    """States known when state ``s`` is expanded: states are numbered in the order found (BFS),
    so they are ``s`` itself and every target of the rows of states 0..s-1."""
    earlier = chain.indices[:chain.indptr[s]]
    return max(s + 1, int(earlier.max()) + 1 if len(earlier) else 1)


@pytest.mark.parametrize(("name", "every"), [("strip", 1), ("strip", 4), ("room-6x3", 1),
                                             ("room-6x3", 500)])
def test_markov_progress_is_reported_at_every_interval_with_exact_counts(
        name: str, every: int, monkeypatch: pytest.MonkeyPatch) -> None:
    """on_progress(expanded, found) at every PROGRESS_EVERY-th state, to the last one, with the
    counts the chain itself implies (not only "non-empty and sorted")."""
    from trisearch.markov import chain as chain_mod
    from trisearch.markov.examples import example

    search_map, params = example(name)
    engine = Engine(World.build(search_map, params, robots=1), robots=1, situation=1,
                    variant="s3")
    seen: list[tuple[int, int]] = []
    monkeypatch.setattr(chain_mod, "PROGRESS_EVERY", every)
    chain = chain_from_engine(engine, on_progress=lambda d, f: seen.append((d, f)))
    assert chain.n_states > 2 * every  # more than one interval
    assert seen == [(s, _found_before(chain, s)) for s in range(0, chain.n_states, every)]


@pytest.mark.parametrize("enabled", [True, False])
def test_chain_leaves_the_garbage_collector_as_it_found_it(enabled: bool) -> None:
    """The exploration pauses the cyclic collector and restores its state afterwards."""
    import gc

    from trisearch.markov.examples import example

    search_map, params = example("strip")
    was = gc.isenabled()
    try:
        gc.enable() if enabled else gc.disable()
        assert build_chain(search_map, params, robots=1).n_states == 21
        assert gc.isenabled() is enabled
    finally:
        gc.enable() if was else gc.disable()
