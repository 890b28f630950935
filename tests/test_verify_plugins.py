"""The two pytest plugins of verify/, in this process (issue 27: their branches had been run
only in subprocesses, which coverage does not see): the record plugin's hooks
(``trisearch.verify.pytest_plugin``) on hand-made reports, the map plugin's options and
defaults (``trisearch.verify.plugin``) on a stand-in config, and its fixtures in an inline
pytest session (``pytester``)."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import pytest

from trisearch.params import Params
from trisearch.verify import plugin
from trisearch.verify import pytest_plugin as record

pytest_plugins = ("pytester",)

ROOT = Path(__file__).resolve().parent.parent


def _report(nodeid: str, when: str, outcome: str, longrepr: str | None = None,
            duration: float = 0.5) -> SimpleNamespace:
    return SimpleNamespace(nodeid=nodeid, when=when, duration=duration, longrepr=longrepr,
                           failed=outcome == "failed", skipped=outcome == "skipped")


@pytest.fixture
def results(monkeypatch) -> dict:
    fresh: dict = {}
    monkeypatch.setattr(record, "_RESULTS", fresh)
    monkeypatch.setattr(record, "COUNTS", {})
    return fresh


@pytest.mark.parametrize("phases,outcome,message", [
    ([("setup", "passed"), ("call", "passed"), ("teardown", "passed")], "passed", None),
    ([("setup", "skipped")], "skipped", None),
    ([("setup", "passed"), ("call", "failed"), ("teardown", "passed")], "failed", "E  boom"),
    ([("setup", "failed")], "failed", None),  # an error in setup: failed, no call message
    ([("setup", "passed"), ("call", "passed"), ("teardown", "failed")], "failed", None),
    ([("setup", "passed"), ("call", "skipped")], "skipped", None),
])
def test_record_outcome_of_each_phase(results: dict, phases, outcome, message) -> None:
    """A failure in any phase makes the test failed (and stays), a skip skipped; only the
    call's failure gives the message (the last line of its report, at most 500 characters)."""
    for when, how in phases:
        record.pytest_runtest_logreport(_report("t::a", when, how, "trace\nE  boom"))
    entry = results["t::a"]
    assert entry["outcome"] == outcome
    assert entry.get("message") == message
    assert entry["duration_s"] == pytest.approx(0.5 * len(phases))


def test_record_message_of_a_failure_without_report(results: dict) -> None:
    record.pytest_runtest_logreport(_report("t::b", "call", "failed", None))
    assert results["t::b"]["message"] == ""
    record.pytest_runtest_logreport(_report("t::c", "call", "failed", "x" * 600))
    assert results["t::c"]["message"] == "x" * 500


def test_record_spec_ids_deselection_and_file(results: dict, tmp_path, monkeypatch) -> None:
    """Collected tests get their spec ids; deselected ones are dropped; the session's end
    writes the record only when TRISEARCH_VERIFY_JSON names a file."""
    def item(nodeid: str, *specs: tuple[str, ...]) -> SimpleNamespace:
        return SimpleNamespace(nodeid=nodeid, iter_markers=lambda name: [
            SimpleNamespace(args=s) for s in specs] if name == "spec" else [])

    items = [item("t::a", ("Thm 3.1",), ("Ass. 2.2", "Ass. 2.4")), item("t::b"), item("t::c")]
    record.pytest_collection_modifyitems(items)
    record.pytest_deselected([items[2]])
    record.pytest_runtest_logreport(_report("t::a", "call", "passed", duration=1.25))
    monkeypatch.delenv("TRISEARCH_VERIFY_JSON", raising=False)
    record.pytest_sessionstart(None)
    record.pytest_sessionfinish(None, 0)
    assert list(tmp_path.iterdir()) == []
    out = tmp_path / "verify.json"
    monkeypatch.setenv("TRISEARCH_VERIFY_JSON", str(out))
    monkeypatch.setenv("TRISEARCH_VERIFY_COMMAND", "trisearch verify")
    record.COUNTS["t::a"] = {"examples": 7, "failed_examples": 1, "counterexamples": ["d"]}
    record.pytest_sessionfinish(None, 1)
    doc = json.loads(out.read_text())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["verify.json"]  # no .tmp left
    assert (doc["command"], doc["exit_status"]) == ("trisearch verify", 1)
    assert doc["tests"] == [
        {"nodeid": "t::a", "outcome": "passed", "duration_s": 1.25,
         "spec": ["Thm 3.1", "Ass. 2.2", "Ass. 2.4"], "examples": 7, "failed_examples": 1,
         "counterexamples": ["d"]},
        {"nodeid": "t::b", "outcome": "not run", "duration_s": 0.0, "spec": [],
         "examples": 0, "failed_examples": 0, "counterexamples": []}]


def _config(tmp_path: Path, options: dict | None = None, ini: dict | None = None):  # noqa: ANN202
    options, ini = options or {}, ini or {}
    return SimpleNamespace(getoption=lambda name: options.get(name),
                           getini=lambda name: ini.get(name, ""), rootpath=tmp_path)


def test_plugin_option_then_ini_then_nothing(tmp_path) -> None:
    """The command line wins; an ini value is read against the rootdir, unless builtin:."""
    both = _config(tmp_path, {"--trisearch-map": "a.wkt"}, {"trisearch_map": "b.wkt"})
    assert plugin._option(both, "map") == "a.wkt"
    assert plugin._option(_config(tmp_path, ini={"trisearch_map": "b.wkt"}), "map") == \
        str(tmp_path / "b.wkt")
    assert plugin._option(_config(tmp_path, ini={"trisearch_map": "builtin:corridor"}),
                          "map") == "builtin:corridor"
    assert plugin._option(_config(tmp_path), "map") is None


def test_plugin_config_is_every_strategys_default_until_unconfigure(tmp_path) -> None:
    from trisearch.strategies import default_params

    toml = tmp_path / "p.toml"
    toml.write_text("[params]\nv_max = 0.5\n")
    conf = _config(tmp_path, {"--trisearch-config": str(toml)})
    try:
        plugin.pytest_configure(conf)
        assert default_params() == Params().replace(v_max=0.5)
    finally:
        plugin.pytest_unconfigure(conf)
    assert default_params() == Params()
    nothing = _config(tmp_path)
    plugin.pytest_configure(nothing)  # no config: the paper's, untouched
    assert default_params() == Params()
    plugin.pytest_unconfigure(nothing)
    assert default_params() == Params()


def test_plugin_bad_config_is_a_usage_error_naming_it(tmp_path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[params]\nv_max = -1\n")
    with pytest.raises(pytest.UsageError, match=r"--trisearch-config .*bad\.toml: .*v_max"):
        plugin.pytest_configure(_config(tmp_path, {"--trisearch-config": str(bad)}))


def test_plugin_loads_builtin_and_file_maps() -> None:
    from trisearch.maps import load_builtin, load_map

    assert plugin.load_map_option("builtin:corridor") == load_builtin("corridor")
    wkt = ROOT / "examples" / "two_rooms.wkt"
    assert plugin.load_map_option(str(wkt)) == load_map(wkt)


_USES_MAP = """
def test_map(trisearch_map, trisearch_params):
    assert trisearch_map.name == "corridor"
    assert trisearch_params.v_max == 1.2
"""


def test_plugin_fixtures_inline(pytester) -> None:
    """In an inline session: the map of --trisearch-map reaches the fixture; without one the
    test fails saying how to give it; a map that cannot be read names the option."""
    pytester.makepyfile(test_uses_map=_USES_MAP)
    ok = pytester.runpytest_inprocess("-p", "no:cacheprovider", "--trisearch-map",
                                      "builtin:corridor")
    ok.assert_outcomes(passed=1)
    none = pytester.runpytest_inprocess("-p", "no:cacheprovider")
    none.assert_outcomes(errors=1)
    none.stdout.fnmatch_lines(["*this test needs a map: run pytest with --trisearch-map FILE*"])
    missing = pytester.runpytest_inprocess("-p", "no:cacheprovider", "--trisearch-map",
                                           str(pytester.path / "nope.geojson"))
    missing.assert_outcomes(errors=1)
    missing.stdout.fnmatch_lines(["*--trisearch-map *nope.geojson: *"])
