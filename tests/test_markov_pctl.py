"""PCTL properties of the exact chain through Storm, and its explicit-format exports (issue 22).

spec: Theorem 3.1
"""

from __future__ import annotations

import pytest

from trisearch.cli.main import main
from trisearch.errors import InputError
from trisearch.markov import analyse, build_chain, chain_from_engine
from trisearch.markov.examples import example, head_on_meeting
from trisearch.markov.pctl import check_properties, state_labels, write_explicit

pytestmark = pytest.mark.spec("Theorem 3.1")


@pytest.fixture(scope="module")
def path4():  # type: ignore[no-untyped-def]
    """Path 0-1-2-3, one robot, situation II: T = 4 or 5 with probability 1/2 each
    (tests/test_markov.py::test_s3_path4_known_answer_with_default_and_tiny_budget)."""
    m, p = example("path-4")
    return build_chain(m, p, robots=1, algorithm="s3", situation=2)


def test_storm_answers_time_bounded_and_reward_properties(path4) -> None:  # type: ignore[no-untyped-def]
    a = analyse(path4)
    ks = (3, 4, 5, 9)
    values = check_properties(path4, [f'P=? [F<={k} "done"]' for k in ks]
                              + ['R{"loops"}=? [F "absorbed"]', 'P=? [F "collision"]',
                                 'P=? [F "trap"]', 'P>=0.5 [F<=4 "done"]',
                                 'P>=0.6 [F<=4 "done"]'])
    for k, v in zip(ks, values, strict=False):
        assert v.value == pytest.approx(float(a.cdf[min(k, a.cdf.size - 1)]), abs=1e-9)
    assert [v.value for v in values[:4]] == pytest.approx([0.0, 0.5, 1.0, 1.0], abs=1e-9)
    assert values[4].value == pytest.approx(4.5, rel=1e-9)
    assert values[5].value == 0.0 and values[6].value == 0.0  # no collision, no trap
    assert values[7].value is True and values[8].value is False


def test_a_trap_is_labelled_and_storm_sees_it() -> None:
    """The hand-made head-on meeting of s3 (tests/test_markov.py): one closed class."""
    eng = head_on_meeting("s3")
    chain = chain_from_engine(eng)
    assert state_labels(chain)["trap"].tolist() == [True]
    [trap, done] = check_properties(chain, ['P=? [F "trap"]', 'P=? [F "done"]'])
    assert trap.value == 1.0 and done.value == 0.0


def test_found_labels_in_situation_one() -> None:
    m, p = example("hexagon")
    chain = build_chain(m, p, robots=2, algorithm="s3", situation=1)
    labels = state_labels(chain)
    assert "found_0" in labels and labels["found_0"][chain.absorbing].all()
    [v] = check_properties(chain, ['P=? [F "found_0"]'])
    assert v.value == pytest.approx(1.0)


def test_bad_properties_are_clear_errors(path4) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError, match="unknown label 'nolabel'; labels: init, absorbed"):
        check_properties(path4, ['P=? [F "nolabel"]'])
    with pytest.raises(InputError, match="unknown reward 'time'"):
        check_properties(path4, ['R{"time"}=? [F "done"]'])
    with pytest.raises(InputError, match="Storm cannot parse it"):
        check_properties(path4, ['P=? [F <= "done"'])
    with pytest.raises(InputError, match="expected a PCTL formula"):
        check_properties(path4, ["  "])


def test_storm_export_reads_back_with_the_same_values(path4, tmp_path) -> None:  # type: ignore[no-untyped-def]
    import stormpy

    paths = write_explicit(path4, tmp_path / "chain")
    assert [p.name for p in paths] == ["chain.tra", "chain.lab", "chain.rew"]
    model = stormpy.build_model_from_explicit(paths[0], paths[1], state_rewards=paths[2])
    assert model.nr_states == path4.n_states and model.nr_transitions == path4.n_transitions
    init = int(next(iter(model.initial_states)))
    for formula, expected in (('P=? [F<=4 "done"]', 0.5), ('R=? [F "absorbed"]', 4.5)):
        res = stormpy.model_checking(model, stormpy.parse_properties(formula)[0])
        assert res.get_value(init) == pytest.approx(expected, rel=1e-9)


def test_prism_export_is_well_formed(path4, tmp_path) -> None:  # type: ignore[no-untyped-def]
    paths = write_explicit(path4, tmp_path / "p", dialect="prism")
    tra, sta, lab, srew = (p.read_text().splitlines() for p in paths)
    n, t = map(int, tra[0].split())
    assert (n, t) == (path4.n_states, path4.n_transitions) and len(tra) == t + 1
    rows: dict[int, float] = {}
    for line in tra[1:]:
        i, _j, prob = line.split()
        rows[int(i)] = rows.get(int(i), 0.0) + float(prob)
    assert sorted(rows) == list(range(n)) and all(abs(v - 1) < 1e-12 for v in rows.values())
    assert sta[0] == "(s)" and len(sta) == n + 1
    names = dict(x.split("=") for x in lab[0].split())
    assert names["0"] == '"init"' and lab[1] == "0: 0"
    steps = int(srew[0].split()[1])
    assert steps == int((~path4.absorbing).sum()) == len(srew) - 1
    with pytest.raises(InputError, match="storm or prism"):
        write_explicit(path4, tmp_path / "x", dialect="mrmc")


def test_markov_command_prints_properties_and_exits_by_them(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    import json

    base = ["markov", "--example", "path-4", "--situation", "2", "--quiet"]
    assert main([*base, "--property", 'P=? [F<=4 "done"]', "--json",
                 "--export", str(tmp_path / "c")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["properties"][0]["value"] == pytest.approx(0.5)
    assert (tmp_path / "c.tra").read_text().startswith("dtmc\n")
    assert main([*base, "--property", 'P>=0.9 [F<=4 "done"]']) == 1
    assert "FALSE" in capsys.readouterr().out
    assert main([*base, "--property", 'P=? [F "nope"]']) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "unknown label 'nope'" in err


def test_dkw_band_catches_a_wrong_distribution() -> None:
    import numpy as np

    from trisearch.plotting.cdf import dkw_epsilon, ecdf, outside_band

    assert dkw_epsilon(200) == pytest.approx(0.09603, abs=1e-5)
    samples = [4] * 50 + [5] * 50  # T = 4 or 5, each half the time (path-4)
    right = np.array([0, 0, 0, 0, 0.5, 1.0])
    assert ecdf(samples, np.arange(6)).tolist() == right.tolist()
    assert outside_band(right, samples) == 0
    assert outside_band(np.array([0, 0, 0, 0, 0.0, 1.0]), samples) == 1  # all mass at 5


def test_markov_plot_draws_the_exact_cdf_beside_the_simulator(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    import json

    png = tmp_path / "cdf.png"
    assert main(["markov", "--example", "path-4", "--situation", "2", "--quiet", "--json",
                 "--plot", str(png), "--mc-runs", "60"]) == 0
    mc = json.loads(capsys.readouterr().out)["monte_carlo"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert mc["runs"] == 60 and mc["outside_band"] == 0 and 4.0 < mc["mean_loops"] < 5.0
    assert main(["markov", "--example", "path-4", "--quiet", "--plot", str(png),
                 "--mc-runs", "0"]) == 2


def test_the_seconds_reward_is_the_expected_search_time(capsys) -> None:  # type: ignore[no-untyped-def]
    """R{"seconds"}: Storm's value = our own linear solve over MarkovChain.loop_seconds = the
    simulator's mean search time (within 4 standard errors); both explorers agree."""
    import json
    import math

    import numpy as np
    from scipy.sparse import identity
    from scipy.sparse.linalg import spsolve

    from trisearch.algorithm import simulate
    from trisearch.kernel.chain import build_chain_compiled

    m, p = example("room")
    chain = build_chain_compiled(m, p, robots=2, algorithm="s3", situation=2, seconds=True)
    [v] = check_properties(chain, ['R{"seconds"}=? [F "absorbed"]'])
    t = np.flatnonzero(~chain.absorbing)
    Q = chain.matrix()[t][:, t]
    ours = float(np.atleast_1d(spsolve((identity(t.size, format="csc") - Q).tocsc(),
                                       chain.loop_seconds[t]))[0])
    assert v.value == pytest.approx(ours, rel=1e-9)
    runs = [simulate(m, p, robots=2, algorithm="s3", situation=2, seed=s).search_time
            for s in range(200)]
    assert abs(np.mean(runs) - ours) < 4 * np.std(runs) / math.sqrt(len(runs))
    without = build_chain_compiled(m, p, robots=2, algorithm="s3", situation=2)
    with pytest.raises(InputError, match="needs a chain built with its headings"):
        check_properties(without, ['R{"seconds"}=? [F "absorbed"]'])
    values = []
    for explorer in ("compiled", "explicit"):
        assert main(["markov", "--example", "room", "--robots", "2", "--situation", "2",
                     "--quiet", "--json", "--no-storm", "--explorer", explorer, "--property",
                     'R{"seconds"}=? [F "absorbed"]']) == 0
        out = json.loads(capsys.readouterr().out)
        assert out["explorer"] == explorer
        values.append(out["properties"][0]["value"])
    assert values[0] == values[1] == pytest.approx(ours, rel=1e-9)


def test_the_seconds_reward_is_exported_and_reads_back(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """--export with the seconds reward: Storm's explicit files read back by stormpy give
    Storm's own R{"seconds"} of the DRN chain; PRISM's .seconds.srew holds the same values."""
    import stormpy

    from trisearch.kernel.chain import build_chain_compiled

    m, p = example("room")
    chain = build_chain_compiled(m, p, robots=2, algorithm="s3", situation=2, seconds=True)
    want = [v.value for v in check_properties(chain, ['R{"seconds"}=? [F "absorbed"]',
                                                      'R{"loops"}=? [F "absorbed"]'])]
    assert want[0] != pytest.approx(want[1])
    paths = write_explicit(chain, tmp_path / "c")
    assert [x.name for x in paths] == ["c.tra", "c.lab", "c.rew", "c.seconds.rew"]
    got = []
    for rew in (paths[3], paths[2]):
        model = stormpy.build_model_from_explicit(paths[0], paths[1], state_rewards=rew)
        init = int(next(iter(model.initial_states)))
        res = stormpy.model_checking(model, stormpy.parse_properties('R=? [F "absorbed"]')[0])
        got.append(res.get_value(init))
    assert got == pytest.approx(want, rel=1e-9)
    prism = write_explicit(chain, tmp_path / "p", dialect="prism")
    assert [x.name for x in prism][-2:] == ["p.srew", "p.seconds.srew"]
    lines = prism[-1].read_text().splitlines()
    values = {int(a): float(b) for a, b in (x.split() for x in lines[1:])}
    assert int(lines[0].split()[1]) == len(values)
    assert values == {s: float(x) for s, x in enumerate(chain.loop_seconds) if x != 0}
    assert [x.name for x in write_explicit(build_chain_compiled(m, p, robots=2, situation=2),
                                           tmp_path / "n")] == ["n.tra", "n.lab", "n.rew"]


def test_markov_export_with_seconds(tmp_path) -> None:  # type: ignore[no-untyped-def]
    base = ["markov", "--example", "room", "--robots", "2", "--situation", "2", "--quiet",
            "--no-storm", "--export"]
    assert main([*base, str(tmp_path / "a"), "--seconds"]) == 0
    assert main([*base, str(tmp_path / "b")]) == 0
    assert (tmp_path / "a.seconds.rew").is_file() and not (tmp_path / "b.seconds.rew").exists()
    loops = [x.split() for x in (tmp_path / "a.rew").read_text().splitlines()]
    secs = [x.split() for x in (tmp_path / "a.seconds.rew").read_text().splitlines()]
    # every loop lasts t_c > 0 seconds at least: the same states carry both rewards
    assert [a for a, _ in loops] == [a for a, _ in secs]
    assert all(v == "1" for _, v in loops) and all(float(v) >= 0.1 for _, v in secs)


@pytest.mark.parametrize(("name", "robots", "sit"), [("room-6x3", 1, 1), ("room", 2, 1),
                                                      ("room", 3, 2), ("hexagon", 2, 2)])
def test_labels_read_from_packed_states_are_the_decoded_ones(name: str, robots: int,
                                                             sit: int) -> None:
    """pctl.state_labels reads positions and found targets straight from the compiled
    explorer's packed states: the same labels as from the decoded StateKeys."""
    import dataclasses

    from trisearch.kernel.chain import build_chain_compiled
    from trisearch.markov.pctl import state_labels

    chain = build_chain_compiled(*example(name), robots=robots, situation=sit,
                                 max_states=20_000)
    decoded = dataclasses.replace(chain, states=list(chain.states))
    fast, slow = state_labels(chain), state_labels(decoded)
    assert list(fast) == list(slow)
    for label in fast:
        assert fast[label].tolist() == slow[label].tolist(), label
    if sit == 1:
        assert any(k.startswith("found_") and fast[k].any() for k in fast)
