"""Public value objects validate themselves: every invalid construction in the table raises
InputError with a message naming the argument and showing the value (issue 27)."""

from __future__ import annotations

import re
from typing import Any

import pytest

from trisearch.algorithm.faults import Faults, RobotFailure
from trisearch.algorithm.variants import Variant
from trisearch.errors import InputError
from trisearch.maps import load_builtin
from trisearch.params import Params
from trisearch.verify.cases import Case

FIG1 = load_builtin("paper-fig1")  # 13 starts
OK_CASE = dict(search_map=FIG1, params=Params(), algorithm="s3", robots=2, situation=1, seed=5)

# (constructor, keyword arguments, a regular expression the message must match: the argument's
# name and the offending value)
INVALID: list[tuple[Any, dict[str, Any], str]] = [
    (RobotFailure, {"robot": -1, "loop": 2}, r"robot must be a non-negative integer, got -1"),
    (RobotFailure, {"robot": 1.5, "loop": 2}, r"robot .* got 1\.5"),
    (RobotFailure, {"robot": True, "loop": 2}, r"robot .* got True"),
    (RobotFailure, {"robot": 1, "loop": -3}, r"loop must be a non-negative integer, got -3"),
    (RobotFailure, {"robot": 1, "loop": "2"}, r"loop .* got '2'"),
    (RobotFailure, {"robot": 1, "loop": 2, "mode": "melt"}, r"mode must be one of .* 'melt'"),
    (RobotFailure, {"robot": 1, "loop": 2, "mode": None}, r"mode .* got None"),
    (Faults, {"failures": None}, r"failures must be a tuple of RobotFailure .* None"),
    (Faults, {"failures": (1, 2)}, r"failures\[0\] must be a RobotFailure, got 1$"),
    (Faults, {"failures": "1@2"}, r"failures .* '1@2'"),
    (Faults, {"failures": (RobotFailure(1, 2), "x")}, r"failures\[1\] must be .* got 'x'$"),
    (Faults, {"failures": (RobotFailure(1, 2), RobotFailure(1, 5))},
     r"robot 1 is given more than one failure"),
    (Faults, {"fail_rate": 1.5}, r"fail rate must be a probability in \[0, 1\], got 1\.5"),
    (Faults, {"fail_rate": -0.0001}, r"fail rate .* got -0\.0001"),
    (Faults, {"fail_rate": float("nan")}, r"fail rate .* got nan"),
    (Faults, {"fail_rate": "0.1"}, r"fail rate .* got '0\.1'"),
    (Faults, {"message_loss": True}, r"message loss .* got True"),
    (Faults, {"message_loss": float("inf")}, r"message loss .* got inf"),
    (Faults, {"message_loss": 1.0000001}, r"message loss .* got 1\.0000001"),
    (Faults, {"rate_mode": "melt"}, r"fail rate mode must be one of .* 'melt'"),
    (Case, {**OK_CASE, "search_map": "paper-fig1"}, r"case: search_map must be a SearchMap, "
     r"got 'paper-fig1'"),
    (Case, {**OK_CASE, "params": {}}, r"case: params must be a Params, got \{\}"),
    (Case, {**OK_CASE, "faults": None}, r"case: faults must be a Faults, got None"),
    (Case, {**OK_CASE, "algorithm": "s9"}, r"case: algorithm: unknown algorithm 's9'"),
    (Case, {**OK_CASE, "robots": 0}, r"case: robots must be an integer in \[1, 13\] .* got 0"),
    (Case, {**OK_CASE, "robots": 14}, r"case: robots .* got 14"),
    (Case, {**OK_CASE, "robots": True}, r"case: robots .* got True"),
    (Case, {**OK_CASE, "robots": 2.0}, r"case: robots .* got 2\.0"),
    (Case, {**OK_CASE, "situation": 3}, r"case: situation must be 1 or 2, got 3"),
    (Case, {**OK_CASE, "situation": True}, r"case: situation .* got True"),
    (Case, {**OK_CASE, "seed": -1}, r"case: seed must be an integer in \[0, 2\*\*63\), got -1"),
    (Case, {**OK_CASE, "seed": 2**63}, r"case: seed .* got 9223372036854775808"),
    (Case, {**OK_CASE, "seed": "5"}, r"case: seed .* got '5'"),
    (Case, {**OK_CASE, "max_loops": 0}, r"case: max_loops must be a positive integer or None, "
     r"got 0"),
    (Case, {**OK_CASE, "max_loops": 1.5}, r"case: max_loops .* got 1\.5"),
    (Case, {**OK_CASE, "max_loops": False}, r"case: max_loops .* got False"),
    (Case, {**OK_CASE, "faults": Faults((RobotFailure(2, 1),))},
     r"robot 2 does not exist \(robots are numbered 0\.\.1\)"),
    (Variant, {"name": "x", "head_on": "swerve"}, r"variant head_on must be one of .* 'swerve'"),
    (Variant, {"name": "x", "ties": "last"}, r"variant ties must be one of .* 'last'"),
    (Params, {"r_rob": -0.25}, r"parameter r_rob must be > 0, got -0\.25"),
    (Params, {"t_c": float("nan")}, r"parameter t_c must be finite, got nan"),
    (Params, {"a": "1"}, r"parameter a must be a number, got '1'"),
    (Params, {"max_bfs_checks": 0}, r"parameter max_bfs_checks must be a positive integer .* "
     r"got 0"),
    (Params, {"r_safe": 0.26}, r"Def\. 2\.2 needs r_safe >= r_rob \+ e, got r_safe = 0\.26"),
]


@pytest.mark.parametrize(("make", "kwargs", "message"), INVALID,
                         ids=[f"{m.__name__}-{i}" for i, (m, _, _) in enumerate(INVALID)])
def test_an_invalid_value_object_is_refused_naming_argument_and_value(
        make: Any, kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(InputError) as info:
        make(**kwargs)
    text = str(info.value)
    assert "\n" not in text
    assert re.search(message, text), text


@pytest.mark.parametrize(("make", "kwargs"), [
    (RobotFailure, {"robot": 0, "loop": 0}),
    (RobotFailure, {"robot": 3, "loop": 10**9, "mode": "vanish"}),
    (Faults, {"failures": [RobotFailure(1, 2), RobotFailure(0, 3)], "fail_rate": 1,
              "message_loss": 0}),
    (Faults, {"fail_rate": 0.0, "message_loss": 1.0, "rate_mode": "vanish"}),
    (Case, OK_CASE),
    (Case, {**OK_CASE, "robots": 13, "situation": 2, "seed": 2**63 - 1, "max_loops": 1,
            "algorithm": Variant("mine"), "faults": Faults((RobotFailure(12, 0),))}),
])
def test_the_edges_of_the_valid_range_are_accepted(make: Any, kwargs: dict[str, Any]) -> None:
    obj = make(**kwargs)
    for name, value in kwargs.items():
        if name == "failures":  # normalised: sorted, a tuple
            assert obj.failures == tuple(sorted(value))
        elif name in ("fail_rate", "message_loss"):  # normalised to float
            assert getattr(obj, name) == float(value)
            assert type(getattr(obj, name)) is float
        else:
            assert getattr(obj, name) is value or getattr(obj, name) == value


def test_faults_takes_its_four_documented_arguments_only() -> None:
    """The per-robot index is derived, never passed: Faults has exactly the four documented
    fields in its constructor, and the index follows the failures given."""
    import inspect

    assert list(inspect.signature(Faults).parameters) == ["failures", "fail_rate", "rate_mode",
                                                          "message_loss"]
    with pytest.raises(TypeError):
        Faults((), 0.0, "stay", 0.0, {})  # type: ignore[call-arg]
    f = Faults((RobotFailure(2, 4, "vanish"),))
    assert [f.failing(0, k, r) for k in (3, 4) for r in (1, 2)] == [None, None, None, "vanish"]
