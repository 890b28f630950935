"""Faults in the compiled kernel: the same runs as the reference (algorithm/faults.py, loop.py).

Each test runs both engines on one map, parameters, seed and fault model and demands the same
JSON, bit for bit (``run --json`` and :func:`trisearch.kernel.differential.first_difference`).
"""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest

from trisearch.algorithm.faults import FAIL_STREAM, LOSS_STREAM, Faults, RobotFailure
from trisearch.algorithm.loop import simulate
from trisearch.algorithm.trace import replay
from trisearch.algorithm.world import World
from trisearch.cli.main import main
from trisearch.draws import draw_uniform
from trisearch.errors import InputError
from trisearch.kernel import _phases, simulate_kernel
from trisearch.kernel._draws import nb_draw_uniform
from trisearch.kernel.differential import compare_runs
from trisearch.kernel.trace import write_kernel_trace
from trisearch.maps import load_builtin
from trisearch.params import Params
from trisearch.verify.cases import Case, run_case


@pytest.fixture(scope="module")
def fig1() -> World:
    return World.build(load_builtin("paper-fig1"), Params(), robots=4)


def test_the_kernel_draws_faults_from_the_reference_streams() -> None:
    assert _phases._FAIL_STREAM == FAIL_STREAM
    assert (_phases._LOSS_POSITION, _phases._LOSS_MAP, _phases._LOSS_CHOICE) == \
        (LOSS_STREAM["position"], LOSS_STREAM["map"], LOSS_STREAM["choice"])
    rng = random.Random(11)
    for _ in range(2000):
        seed, loop, robot = rng.randrange(2**63), rng.randrange(10**7), rng.randrange(200)
        stream = rng.choice([FAIL_STREAM, *LOSS_STREAM.values()]) + rng.randrange(200)
        assert nb_draw_uniform(seed, loop, robot, stream) == draw_uniform(seed, loop, robot,
                                                                          stream)


FAULT_ARGS = {
    "stay": ["--fail", "0@20:stay"],
    "vanish": ["--fail", "1@12:vanish"],
    "fail-rate": ["--fail-rate", "0.02"],
    "fail-rate-vanish": ["--fail-rate", "0.03", "--fail-mode", "vanish"],
    "message-loss": ["--message-loss", "0.25"],
    "mixed": ["--fail", "0@3:stay", "--fail", "2@0:vanish", "--message-loss", "0.1"],
}


@pytest.mark.parametrize("kind", sorted(FAULT_ARGS))
@pytest.mark.parametrize("situation", ["1", "2"])
def test_run_engine_kernel_with_faults_prints_the_reference_json(
        kind: str, situation: str, capsys: pytest.CaptureFixture) -> None:
    out = []
    for engine in ("reference", "kernel"):
        assert main(["run", "--builtin", "paper-fig1", "--robots", "3", "--seed", "3",
                     "--situation", situation, "--max-loops", "400", "--json",
                     "--engine", engine, *FAULT_ARGS[kind]]) == 0
        out.append(capsys.readouterr().out)
    assert out[0] == out[1]
    summary = json.loads(out[0])
    assert summary["faults"]["model"]["failures"] or summary["faults"]["model"]["fail_rate"] \
        or summary["faults"]["model"]["message_loss"]


@pytest.mark.parametrize("faults, reason", [
    (Faults((RobotFailure(0, 3), RobotFailure(1, 5, "vanish"))), "every robot has failed"),
    (Faults(fail_rate=0.2, rate_mode="vanish"), "every robot has failed"),
])
def test_the_failed_stop_is_the_reference_s(fig1: World, faults: Faults, reason: str) -> None:
    diff, ref, ker = compare_runs(fig1, algorithm="s3", robots=2, situation=1, seed=0,
                                  faults=faults)
    assert diff is None and ref.reason == reason == ker.reason
    assert ker.summary()["faults"]["working_at_end"] == 0


def test_the_deadlock_stop_is_the_reference_s() -> None:
    """A robot that stays at loop 0 in the corridor: the other waits forever (test_faults)."""
    world = World.build(load_builtin("corridor"), Params(), robots=2)
    diff, ref, ker = compare_runs(world, algorithm="s3", robots=2, situation=1, seed=0,
                                  faults=Faults((RobotFailure(0, 0),)))
    assert diff is None, diff
    assert ker.stop == "deadlock" and ref.reason == ker.reason and not ker.terminated


def test_vanished_robots_leave_collisions_and_clearance(fig1: World) -> None:
    """Runs in which a vanished robot's vertex is entered later: counted as the reference does
    (present up to the failure loop, absent from its motion on)."""
    entered = 0
    for seed in range(6):
        faults = Faults((RobotFailure(seed % 4, 2 + seed, "vanish"),), message_loss=0.05)
        diff, ref, ker = compare_runs(fig1, algorithm="s3", robots=4, situation=2, seed=seed,
                                      faults=faults, max_loops=300)
        assert diff is None, (seed, diff)
        i, k = seed % 4, 2 + seed
        if k < ker.loops and any(int(ker.positions[q, j]) == int(ker.positions[k, i])
                                 for q in range(k + 1, ker.positions.shape[0])
                                 for j in range(4) if j != i):
            entered += 1
    assert entered > 0  # the presence mask mattered in some run


def test_simulate_kernel_checks_its_faults(fig1: World) -> None:
    with pytest.raises(InputError, match="robot 5 does not exist"):
        simulate_kernel(None, world=fig1, robots=3, faults=Faults((RobotFailure(5, 1),)))
    with pytest.raises(InputError, match="Faults"):
        simulate_kernel(None, world=fig1, robots=3, faults={"fail_rate": 0.1})  # type: ignore


def test_a_faulty_kernel_trace_replays_against_the_reference(fig1: World, tmp_path: Path
                                                            ) -> None:
    faults = Faults((RobotFailure(1, 4, "stay"),), message_loss=0.2)
    ker = simulate_kernel(None, world=fig1, robots=3, situation=2, seed=5, faults=faults,
                          max_loops=500)
    path = tmp_path / "trace.jsonl"
    write_kernel_trace(ker, path)
    assert json.loads(path.read_text().splitlines()[0])["faults"] == faults.to_dict()
    assert replay(path, search_map=load_builtin("paper-fig1")).summary() == ker.summary()


def test_verify_runs_faulty_cases_on_the_kernel() -> None:
    case = Case(load_builtin("paper-fig1"), Params(), "s3", 3, 2, 7,
                faults=Faults((RobotFailure(2, 9, "vanish"),), message_loss=0.1), max_loops=500)
    ker, ref = run_case(case, engine="kernel"), run_case(case, engine="reference")
    assert type(ker).__name__ == "KernelRun"
    assert ker.fault_report == ref.summary()["faults"] and ker.paths == ref.paths
    assert ker.collisions == ref.collisions and ker.reason == ref.reason


def test_compare_with_faults_runs_on_the_kernel(tmp_path: Path,
                                                capsys: pytest.CaptureFixture) -> None:
    out = []
    for engine in ("kernel", "reference"):
        assert main(["compare", "--builtin", "paper-fig1", "--algorithms", "s3", "--robots",
                     "3", "--runs", "3", "--situation", "1,2", "--fail", "0@15:vanish",
                     "--message-loss", "0.1", "--max-loops", "400", "--json", "--quiet",
                     "--engine", engine, "--db", str(tmp_path / f"{engine}.sqlite")]) == 0
        d = json.loads(capsys.readouterr().out)
        out.append((d["cells"], d["faults"]))
    assert out[0] == out[1] and out[0][1]["message_loss"] == 0.1


def test_fail_rate_and_loss_give_the_same_json_text(fig1: World) -> None:
    """Both random fault kinds at once: the summaries serialise to the same text."""
    faults = Faults(fail_rate=0.01, message_loss=0.3)
    a = simulate(None, world=fig1, robots=4, situation=2, seed=9, faults=faults, max_loops=300)
    b = simulate_kernel(None, world=fig1, robots=4, situation=2, seed=9, faults=faults,
                        max_loops=300)
    assert json.dumps(a.summary()) == json.dumps(b.summary())


def test_run_engine_kernel_plot_draws_the_kernel_s_routes(tmp_path: Path,
                                                          capsys: pytest.CaptureFixture) -> None:
    """``run --engine kernel --plot`` (with faults too) draws PNGs from the kernel's
    positions; the printed summary is the one without --plot."""
    common = ["run", "--builtin", "paper-fig1", "--robots", "3", "--seed", "1", "--json",
              "--engine", "kernel", "--fail", "1@6:stay"]
    assert main(common) == 0
    plain = capsys.readouterr().out
    png, one = tmp_path / "routes.png", tmp_path / "robot0.png"
    assert main([*common, "--plot", str(png), "--plot-robot", "0", str(one)]) == 0
    assert capsys.readouterr().out == plain
    for p in (png, one):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 5000
