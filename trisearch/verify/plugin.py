"""The pytest plugin ``trisearch`` (entry point ``pytest11``): test *your* maps in your own CI.

Installed with the package, it adds

* ``--trisearch-map FILE`` (.geojson/.json, .wkt, ROS .yaml, or ``builtin:NAME``) and
  ``--trisearch-config FILE.toml`` (parameters, as for ``trisearch run --config``);
* ``--trisearch-strict``: a property that is *not promised* on the map fails the test;
* the session fixtures ``trisearch_map`` (the :class:`~trisearch.maps.SearchMap`),
  ``trisearch_params`` (the :class:`~trisearch.params.Params`), ``trisearch_space`` (a
  :class:`~trisearch.strategies.MapSpace`, the map's geometry computed once, for
  :func:`trisearch.strategies.runs_on`) and ``trisearch_judge`` (a
  :class:`~trisearch.verify.onmap.CaseJudge`: call it with a case).

The judge speaks the verdicts of ``trisearch verify`` (:mod:`trisearch.verdict`): a property
that *fails* fails the test; one that is *not promised* (the map breaks an assumption the
property needs, e.g. the coverage certificate) or *inconclusive* (the run was cut by the loop
cap below the theorem's bound) does not, and issues a ``VerdictWarning`` saying why, shown in
pytest's warnings summary (``-W error::trisearch.verdict.VerdictWarning`` makes them errors).

The parameters of ``--trisearch-config`` are also the default of every strategy given none:
``runs_on(trisearch_map)``, ``environments()``, ``corridor_environments()``.

Defaults can be set in the ini file (``trisearch_map = floors/level2.geojson``,
``trisearch_config = ...``, relative to the rootdir); a test that asks for a map when none is
given fails with a message saying so.
Example (``examples/test_my_map.py`` in the repository)::

    from hypothesis import given, settings
    from trisearch.strategies import runs_on

    def test_s3_on_my_map(trisearch_space, trisearch_judge):
        @settings(max_examples=20, database=None, deadline=None)
        @given(runs_on(trisearch_space, robots=(1, 5), algorithms="s3"))
        def inner(case):
            trisearch_judge(case)  # fails only on a property that fails
        inner()

Run it with ``pytest --trisearch-map my_floor.geojson test_my_map.py``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from trisearch.errors import InputError

__all__ = ["load_map_option", "pytest_addoption", "trisearch_judge", "trisearch_map",
           "trisearch_params", "trisearch_space"]


def pytest_addoption(parser: pytest.Parser) -> None:
    """Register ``--trisearch-map`` and ``--trisearch-config``."""
    group = parser.getgroup("trisearch", "trisearch: verify search on your maps")
    group.addoption("--trisearch-map", metavar="FILE", default=None,
                    help="map for the trisearch_map / trisearch_space fixtures "
                    "(.geojson, .wkt, ROS .yaml, or builtin:NAME)")
    group.addoption("--trisearch-config", metavar="FILE.toml", default=None,
                    help="parameters for trisearch_params (default: the paper's)")
    group.addoption("--trisearch-strict", action="store_true", default=False,
                    help="a property not promised on the map (it breaks an assumption) "
                    "fails the test (default: a warning)")
    parser.addini("trisearch_map", "default for --trisearch-map (relative to the rootdir)",
                  default="")
    parser.addini("trisearch_config", "default for --trisearch-config (relative to the "
                  "rootdir)", default="")


def pytest_configure(config: pytest.Config) -> None:
    """``--trisearch-config`` (or the ini key ``trisearch_config``) becomes the default of
    every strategy given no parameters (:func:`trisearch.strategies.runs_on` on a map,
    ``environments()``, ...), so that a map drawn for a TurtleBot3 is read on its grid."""
    value = _option(config, "config")
    if value:  # (no import of the strategies, hypothesis and shapely otherwise)
        from trisearch.strategies import use_default_params

        use_default_params(_load_params(value))


def pytest_unconfigure(config: pytest.Config) -> None:
    """The paper's parameters again (pytest may run again in the same process)."""
    if _option(config, "config"):
        from trisearch.strategies import use_default_params

        use_default_params(None)


def _load_params(value: str):  # type: ignore[no-untyped-def]
    from trisearch.params import Params

    try:
        return Params.from_toml(value)
    except InputError as exc:
        raise pytest.UsageError(f"--trisearch-config {value}: {exc}") from None


def _option(config: pytest.Config, name: str) -> str | None:
    """The command-line value, else the ini value resolved against the rootdir."""
    value = config.getoption(f"--trisearch-{name}")
    if value:
        return str(value)
    ini = str(config.getini(f"trisearch_{name}") or "")
    if not ini:
        return None
    if ini.startswith("builtin:"):
        return ini
    return str(Path(str(config.rootpath)) / ini)


def load_map_option(value: str):  # type: ignore[no-untyped-def]
    """Load the map named by ``--trisearch-map`` (``builtin:NAME`` or a file)."""
    from trisearch.maps import load_builtin, load_map

    if value.startswith("builtin:"):
        return load_builtin(value.split(":", 1)[1])
    return load_map(Path(value))


@pytest.fixture(scope="session")
def trisearch_map(request: pytest.FixtureRequest):  # type: ignore[no-untyped-def]
    """The map given by ``--trisearch-map``."""
    value = _option(request.config, "map")
    if not value:
        pytest.fail("this test needs a map: run pytest with --trisearch-map FILE (or set "
                    "trisearch_map in the pytest ini file)", pytrace=False)
    try:
        return load_map_option(value)
    except InputError as exc:
        pytest.fail(f"--trisearch-map {value}: {exc}", pytrace=False)


@pytest.fixture(scope="session")
def trisearch_params(request: pytest.FixtureRequest):  # type: ignore[no-untyped-def]
    """The parameters given by ``--trisearch-config`` (default: the paper's); the same ones
    every strategy given none uses (:func:`trisearch.strategies.default_params`)."""
    from trisearch.strategies import default_params

    return default_params()


@pytest.fixture(scope="session")
def trisearch_space(trisearch_map, trisearch_params):  # type: ignore[no-untyped-def]
    """The map's geometry under the parameters, computed once for the session."""
    from trisearch.strategies import MapSpace

    try:
        return MapSpace.of(trisearch_map, trisearch_params)
    except InputError as exc:
        pytest.fail(f"--trisearch-map: {exc}", pytrace=False)


@pytest.fixture(scope="session")
def trisearch_judge(request: pytest.FixtureRequest, trisearch_space):  # type: ignore[no-untyped-def]
    """A :class:`~trisearch.verify.onmap.CaseJudge` of the map (``--trisearch-strict``)."""
    from trisearch.verify.onmap import CaseJudge

    return CaseJudge(trisearch_space, strict=bool(request.config.getoption("--trisearch-strict")))
