"""PCTL edges (issue 22): every property Storm cannot answer is a one-line InputError, the
step bound of each operator, and the limits on how many properties one call takes."""

from __future__ import annotations

import pytest

from trisearch.cli.main import main
from trisearch.errors import InputError
from trisearch.kernel.chain import build_chain_compiled
from trisearch.markov import example
from trisearch.markov.pctl import (
    MAX_PROPERTIES,
    _resolve_labels,
    check_properties,
    parse_properties,
    property_bound,
)


@pytest.fixture(scope="module")
def chain():  # type: ignore[no-untyped-def]
    return build_chain_compiled(*example("room"), robots=1, algorithm="s3", situation=2)


def test_instant_and_next_bounds() -> None:
    assert property_bound('R{"loops"}=? [I=7]') == 7
    assert property_bound('P=? [X X "done"]') == 2
    assert property_bound('R{"loops"}=? [I "done"]') is None
    assert property_bound(None) is None  # type: ignore[arg-type]


@pytest.mark.parametrize(("formula", "message"), [
    ('P=? [F<=0.5 "done"]', "Storm cannot check it: InvalidPropertyException: Formula needs "
                            "to have discrete upper step bound"),
    ('multi(P>=0.5 [F "done"], P>=0.5 [F "done"])', "Storm cannot check it"),
    ('R{"loops"}=? [F<=3 "done"]', "Storm gives no value for it"),
    ('quantile(max k, P>=0.9 [F<=k "done"])', "Storm gives no value for it"),
])
def test_what_storm_cannot_answer_is_an_input_error(chain, formula: str,  # type: ignore[no-untyped-def]
                                                     message: str) -> None:
    with pytest.raises(InputError, match="^--property ") as err:
        check_properties(chain, [formula])
    assert message in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize(("formula", "message"), [
    ('R{"loops"}=? [F<=3 "done"]', "Storm gives no value for it"),
    ('P=? [F<=0.5 "done"]', "discrete upper step bound"),  # Storm logs it on fd 2 itself
])
def test_the_markov_command_says_it_in_one_line(capfd, formula: str,  # type: ignore[no-untyped-def]
                                                 message: str) -> None:
    assert main(["markov", "--example", "room", "--situation", "2", "--quiet",
                 "--horizon", "none", "--property", formula]) == 2
    err = capfd.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_values_without_bounds_and_qualitative_ones(chain) -> None:  # type: ignore[no-untyped-def]
    lra, qual = check_properties(chain, ['LRA=? ["done"]', 'P>=0.5 [F "done"]'])
    assert lra.value == pytest.approx(1.0, abs=1e-9) and lra.bounds is None
    assert qual.value is True and qual.bounds is None


def test_one_formula_per_property_and_at_most_the_limit(chain) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError, match="give one formula per --property"):
        parse_properties(['P=? [F "done"]; P=? [G "done"]'])
    many = ['P=? [F "done"]'] * (MAX_PROPERTIES + 1)
    with pytest.raises(InputError, match=f"at most {MAX_PROPERTIES} properties, got "
                                         f"{MAX_PROPERTIES + 1}"):
        parse_properties(many)
    with pytest.raises(InputError, match=f"at most {MAX_PROPERTIES} properties"):
        check_properties(chain, many)
    with pytest.raises(InputError, match="expected a PCTL formula, got 5"):
        _resolve_labels(5, {})  # type: ignore[arg-type]
