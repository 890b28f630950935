"""Regression tests of issue 14: every failure class the fuzzing pass found, one case each.

Each case runs the console entry point in-process and demands exit 2 with exactly one line on
stderr that names the problem (never a traceback), or -- for outputs -- that nothing the
program did not write is changed.
"""

from __future__ import annotations

import json
import os
import sqlite3
import warnings
from collections.abc import Callable
from pathlib import Path

import pytest

from trisearch.cli.main import main

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SQUARE = [[[0, 0], [10, 0], [10, 8], [0, 8], [0, 0]]]


def fc(*features: dict, meta: dict | None = None) -> str:
    doc: dict = {"type": "FeatureCollection", "features": list(features)}
    if meta is not None:
        doc["trisearch"] = meta
    return json.dumps(doc)


def area(coords: object = SQUARE, **props: object) -> dict:
    return {"type": "Feature", "properties": {"role": "area", **props},
            "geometry": {"type": "Polygon", "coordinates": coords}}


def one_error_line(capsys: pytest.CaptureFixture[str], argv: list[str], *needles: str) -> str:
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for needle in needles:
        assert needle in err, err
    return err


# -- maps: every reader refuses with one line -------------------------------------------------
def _geojson(text: str) -> Callable[[Path], Path]:
    def make(d: Path) -> Path:
        p = d / "m.geojson"
        p.write_text(text, encoding="utf-8")
        return p
    return make


def _yaml(text: str, image: bytes | None = None) -> Callable[[Path], Path]:
    def make(d: Path) -> Path:
        if image is not None:
            (d / "m.pgm").write_bytes(image)
        p = d / "m.yaml"
        p.write_text(text, encoding="utf-8")
        return p
    return make


PGM = b"P5 4 4 255\n" + bytes([254] * 16)
GOOD_YAML = ("image: m.pgm\nresolution: {res}\norigin: {origin}\nnegate: 0\n"
             "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
LAUGHS = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{chr(98 + k)}: &{chr(98 + k)} [{', '.join([f'*{chr(97 + k)}'] * 10)}]\n" for k in range(8)
) + "image: m.pgm\nresolution: 0.05\norigin: *i\nnegate: 0\noccupied_thresh: 0.65\n" \
    "free_thresh: 0.196\n"

MAP_CASES: dict[str, tuple[Callable[[Path], Path], str]] = {
    "json nested 990 levels": (_geojson("[" * 990 + "]" * 990), "nested 990 levels"),
    "json 4301-digit number": (_geojson(fc(area()).replace("[10, 8]",
                                                           "[1" + "0" * 4300 + ", 8]")),
                               "integer of 4301 digits"),
    "400-digit integer coordinate": (_geojson(fc(area()).replace("[10, 0]",
                                                                 "[1" + "0" * 399 + ", 0]")),
                                     "digits"),
    "coordinate 1e200": (_geojson(fc(area([[[0, 0], [1e200, 0], [1, 1], [0, 0]]]))), "beyond"),
    "grid origin 1e300": (_geojson(fc(area(), meta={"grid": {"origin": [1e300, 0]}})),
                          "beyond"),
    "boolean coordinate": (_geojson(fc(area([[[0, 0], [True, 0], [1, 1], [0, 0]]]))),
                           "2 or 3 numbers"),
    "boolean orientation": (_geojson(fc(area(), meta={"grid": {"orientation_deg": True}})),
                            "must be a number"),
    "yaml billion laughs": (_yaml(LAUGHS, PGM), "aliases"),
    "yaml nested 1e5 levels": (_yaml("[" * 100_000 + "]" * 100_000), "nested"),
    "yaml 400-digit resolution": (_yaml(GOOD_YAML.format(res="1" + "0" * 399,
                                                         origin="[0, 0, 0]"), PGM), "digits"),
    "yaml resolution 1e300": (_yaml(GOOD_YAML.format(res="1e300", origin="[0, 0, 0]"), PGM),
                              "too large"),
    "yaml origin 1e300": (_yaml(GOOD_YAML.format(res="0.05", origin="[1e300, 0, 0]"), PGM),
                          "too large"),
    "yaml boolean resolution": (_yaml(GOOD_YAML.format(res="true", origin="[0, 0, 0]"), PGM),
                                "must be a number"),
    "image name of 5000 characters": (_yaml(GOOD_YAML.replace("m.pgm", "x" * 5000).format(
        res="0.05", origin="[0, 0, 0]")), "5000 characters"),
    "map not UTF-8": (lambda d: (d / "m.wkt").write_bytes(b"\xff\xfe area") and d / "m.wkt",
                      "not UTF-8"),
    "wkt huge coordinate": (lambda d: (d / "m.wkt").write_text(
        "POLYGON ((0 0, 1" + "0" * 400 + " 0, 1 1, 0 0))") and d / "m.wkt", "NaN or infinite"),
    "map is a directory": (lambda d: (d / "m.geojson").mkdir() or d / "m.geojson",
                           "directory"),
}


@pytest.mark.parametrize("name", sorted(MAP_CASES))
def test_hostile_map_is_one_line_exit_2(name: str, tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    make, needle = MAP_CASES[name]
    path = make(tmp_path)
    one_error_line(capsys, ["check", str(path)], needle)


def test_map_linked_to_dev_zero_is_refused_without_reading(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    link = tmp_path / "zero.geojson"
    link.symlink_to("/dev/zero")
    one_error_line(capsys, ["check", str(link)], "character device")


def test_map_behind_an_unreadable_directory(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    real_stat = os.stat

    def denied(path: object, *a: object, **k: object) -> os.stat_result:
        if str(path).endswith("m.geojson"):
            raise PermissionError(13, "Permission denied", str(path))
        return real_stat(path, *a, **k)  # type: ignore[arg-type]

    monkeypatch.setattr(os, "stat", denied)
    one_error_line(capsys, ["check", str(tmp_path / "m.geojson")], "permission denied")


def test_lone_surrogate_in_a_name_prints(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "m.geojson"
    p.write_text(fc(area([[[0, 0], [1, 0], [0, 0]]], name="\\ud800")).replace("\\\\", "\\"))
    one_error_line(capsys, ["check", str(p)], "feature 0")


def test_no_shapely_warning_leaks(tmp_path: Path) -> None:
    from trisearch.errors import MapError
    from trisearch.maps import loads_geojson

    text = fc(area([[[0, 0], [1e7, 1e7], [1e7, 0], [0, 1e7], [0, 0]]]))  # a bow-tie
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(MapError):
            loads_geojson(text)


# -- parameters and flags ---------------------------------------------------------------------
@pytest.mark.parametrize(("flags", "needle"), [
    (["--a", "1e-308"], "sane range"),
    (["--a", "1e308"], "sane range"),
    (["--r-safe", "1e308"], "sane range"),
    (["--r-st", "nan"], "finite"),
    (["--r-st", "1e-6"], "too small for map"),
])
def test_extreme_parameters(flags: list[str], needle: str,
                            capsys: pytest.CaptureFixture[str]) -> None:
    one_error_line(capsys, ["check", "--builtin", "paper-fig1", *flags], needle)


def test_config_not_utf8_or_deep(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_bytes(b"a = 1.0\n\xff\n")
    one_error_line(capsys, ["params", "--config", str(bad)], "not UTF-8")
    deep = tmp_path / "deep.toml"
    deep.write_text("[" + ".".join(["t"] * 2000) + "]\nx = 1\n")
    one_error_line(capsys, ["params", "--config", str(deep)], "nested")


@pytest.mark.parametrize("argv", [
    ["compare", "--builtin", "paper-fig1", "--robots", "1-1000000000", "--runs", "1"],
    ["report", "--builtin", "paper-fig1", "--robots", "1-1000000000", "--out", "{tmp}/r"],
    ["compare", "--builtin", "paper-fig1", "--runs", "1000000000"],
])
def test_huge_ranges_are_refused_at_once(argv: list[str], tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    one_error_line(capsys, argv + ["--db", str(tmp_path / "x.sqlite")] if argv[0] == "compare"
                   else argv)


@pytest.mark.parametrize("value", ["-1", "nan", "0"])
def test_markov_max_seconds_must_be_positive(value: str,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    one_error_line(capsys, ["markov", "--example", "path-3", "--max-seconds", value,
                            "--no-storm"], "--max-seconds")


def test_plot_with_unknown_format(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    one_error_line(capsys, ["run", "--builtin", "paper-fig1", "--plot", str(tmp_path / "x.xyz")],
                   "picture format")


def test_no_command_says_so(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    err = capsys.readouterr().err
    assert "no command given" in err and "usage" in err


# -- outputs never destroy --------------------------------------------------------------------
def test_trace_and_plot_never_replace_links_or_fifos(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    link = tmp_path / "t.jsonl"
    link.symlink_to(victim)
    fifo = tmp_path / "p.png"
    os.mkfifo(fifo)
    one_error_line(capsys, ["run", "--builtin", "paper-fig1", "--trace", str(link)],
                   "symbolic link")
    one_error_line(capsys, ["run", "--builtin", "paper-fig1", "--plot", str(fifo)], "FIFO")
    assert link.is_symlink() and victim.read_text() == "keep me"
    one_error_line(capsys, ["run", "--builtin", "paper-fig1", "--trace", "/dev/null"], "device")


def test_outputs_into_missing_or_odd_places(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    a_file = tmp_path / "f"
    a_file.write_text("x")
    one_error_line(capsys, ["report", "--builtin", "paper-fig1", "--out", ""], "empty")
    one_error_line(capsys, ["report", "--builtin", "paper-fig1", "--out", str(a_file)],
                   "not a directory")
    one_error_line(capsys, ["compare", "--builtin", "paper-fig1", "--runs", "1", "--robots", "1",
                            "--algorithms", "s3", "--db", str(tmp_path / "d.sqlite"),
                            "--out", str(a_file), "--no-progress"], "not a directory")
    one_error_line(capsys, ["run", "--builtin", "paper-fig1", "--trace",
                            str(tmp_path / "nowhere" / "t.jsonl")], "does not exist")
    assert a_file.read_text() == "x"


def test_unwritable_output_directory(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                     monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(os, "access", lambda *a, **k: False)
    one_error_line(capsys, ["run", "--builtin", "paper-fig1", "--trace",
                            str(tmp_path / "t.jsonl")], "not writable")


def test_plot_files_get_ordinary_permissions(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "r.png"
    old = os.umask(0o022)
    try:
        assert main(["run", "--builtin", "paper-fig1", "--robots", "1", "--plot", str(png)]) == 0
    finally:
        os.umask(old)
    assert png.stat().st_mode & 0o777 == 0o644


# -- stores, traces, counterexamples ----------------------------------------------------------
def _db_with(tmp_path: Path, sql: str) -> Path:
    db = tmp_path / "x.sqlite"
    with sqlite3.connect(db) as c:
        c.executescript(sql)
    c.close()
    return db


@pytest.mark.parametrize(("sql", "needle"), [
    ("CREATE TABLE runs (a TEXT, b TEXT);", "columns"),
    ("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
     "CREATE TABLE other (x); CREATE TRIGGER t AFTER INSERT ON meta BEGIN "
     "INSERT INTO other VALUES (1); END;", "did not create"),
])
def test_foreign_database_is_refused(sql: str, needle: str, tmp_path: Path,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    db = _db_with(tmp_path, sql)
    before = db.read_bytes()
    one_error_line(capsys, ["compare", "--builtin", "paper-fig1", "--runs", "1", "--robots", "1",
                            "--algorithms", "s3", "--db", str(db), "--no-progress"], needle)
    assert db.read_bytes() == before


def test_database_that_is_not_sqlite(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    db = tmp_path / "x.sqlite"
    db.write_text("hello")
    one_error_line(capsys, ["compare", "--builtin", "paper-fig1", "--runs", "1", "--robots", "1",
                            "--algorithms", "s3", "--db", str(db), "--no-progress"],
                   "not a usable SQLite database")


def test_unknown_scheduler_address(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    one_error_line(capsys, ["compare", "--builtin", "paper-fig1", "--runs", "1", "--robots", "1",
                            "--algorithms", "s3", "--db", str(tmp_path / "d.sqlite"),
                            "--scheduler", "foo", "--no-progress"], "--scheduler")


@pytest.fixture(scope="module")
def good_trace(tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    d = tmp_path_factory.mktemp("trace")
    assert main(["run", "--builtin", "paper-fig1", "--robots", "1", "--trace",
                 str(d / "t.jsonl")]) == 0
    return [json.loads(ln) for ln in (d / "t.jsonl").read_text().splitlines()]


def _tamper(lines: list[dict], how: str) -> list[dict]:
    out = json.loads(json.dumps(lines))
    head = out[0]
    if how == "bfs is a string":
        head["variant"]["bfs"] = "x"
    elif how == "situation 1.5":
        head["situation"] = 1.5
    elif how == "empty params":
        head["params"] = {}
    elif how == "renamed result line":
        out[-1]["type"] = "results"
    elif how == "no robots":
        del head["robots"]
    elif how == "starts not vertices":
        head["starts"] = [["a", None]]
    elif how == "loop renumbered":
        out[1]["loop"] = 5
    elif how == "header is a list":
        out[0] = [1, 2]
    return out


@pytest.mark.parametrize("how", ["bfs is a string", "situation 1.5", "empty params",
                                 "renamed result line", "no robots", "starts not vertices",
                                 "loop renumbered", "header is a list"])
def test_tampered_trace_does_not_reproduce(how: str, good_trace: list[dict], tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "t.jsonl"
    p.write_text("\n".join(json.dumps(d) for d in _tamper(good_trace, how)) + "\n")
    one_error_line(capsys, ["replay", str(p)])


def test_trace_not_utf8_or_not_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "t.jsonl"
    p.write_bytes(b'{"type": "header"\xff}\n')
    one_error_line(capsys, ["replay", str(p)], "not UTF-8")
    p.write_text("[" * 5000 + "\n")
    one_error_line(capsys, ["replay", str(p)], "nested")


@pytest.mark.parametrize("run", [
    {},
    {"property": "x", "algorithm": "s3", "robots": 1, "situation": 1, "seed": 0},
    {"property": "collision-free-discrete", "algorithm": "s3", "robots": "2", "situation": 1,
     "seed": 0},
    [1, 2, 3],
])
def test_malformed_counterexample_directory(run: object, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    d = tmp_path / "ce"
    d.mkdir()
    (d / "run.json").write_text(json.dumps(run))
    one_error_line(capsys, ["replay", str(d)])


def test_spec_item_that_is_not_a_list(tmp_path: Path) -> None:
    from trisearch.errors import InputError
    from trisearch.report.correctness import load_spec

    (tmp_path / "a.toml").write_text('item = "not a list"\n')
    with pytest.raises(InputError, match="array of tables"):
        load_spec(tmp_path)
    (tmp_path / "a.toml").write_text('[[item]]\nid = "x"\nverified_by = "t"\n')
    with pytest.raises(InputError, match="must be a list"):
        load_spec(tmp_path)


# -- the newcomer's first hour ----------------------------------------------------------------
@pytest.mark.parametrize("name", ["two_rooms.geojson", "two_rooms.wkt"])
def test_readme_example_runs_with_default_robots(name: str,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(EXAMPLES / name)]) == 0
    assert "3 robot(s)" in capsys.readouterr().out


def test_compare_help_is_clean(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["compare", "--help"])
    assert "{1,2,1,2}" not in capsys.readouterr().out


def test_params_has_a_sources_column(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cfg = tmp_path / "p.toml"
    cfg.write_text("[params]\na = 2.0\nr_st = 3.0\nr_so = 3.0\nr_c = 5.0\n")
    assert main(["params", "--config", str(cfg), "--r-c", "6"]) == 0
    rows = {ln.split()[0]: ln for ln in capsys.readouterr().out.splitlines()}
    assert "source" in rows["parameter"]
    assert rows["a"].rstrip().endswith(f"--config {cfg}")
    assert rows["r_c"].rstrip().endswith("flag --r-c")
    assert "default: our assumption: the Pioneer 3-DX radius" in rows["r_rob"]


def test_run_summary_speaks_metres(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(EXAMPLES / "two_rooms.geojson"), "--robots", "1"]) == 0
    found = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("  target")]
    assert found and all(" m, " in ln and "vertex" not in ln for ln in found)


def test_confidence_intervals_respect_skewed_data() -> None:
    from trisearch.report.correctness import bootstrap_mean_ci

    skewed = [10.0] * 19 + [20_000.0]  # a Student t interval here reaches below zero
    lo, hi = bootstrap_mean_ci(skewed)
    assert 10.0 <= lo < sum(skewed) / len(skewed) < hi <= 20_000.0
    assert bootstrap_mean_ci([5.0]) is None


def test_database_with_text_that_is_not_utf8(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    from trisearch.sweep.store import SweepStore

    db = tmp_path / "x.sqlite"
    SweepStore(db, map_name="m", map_hash="h", params_hash="p", code_version="v").close()
    for suffix in ("-wal", "-shm"):
        (tmp_path / f"x.sqlite{suffix}").unlink(missing_ok=True)
    db.write_bytes(db.read_bytes().replace(b"runs", b"\xffuns"))
    one_error_line(capsys, ["compare", "--builtin", "paper-fig1", "--runs", "1", "--robots", "1",
                            "--algorithms", "s3", "--db", str(db), "--no-progress"],
                   "not a usable SQLite database")


def test_large_check_says_it_will_take_a_while(capsys: pytest.CaptureFixture[str],
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    import trisearch.cli.check as check_cli

    monkeypatch.setattr(check_cli, "LARGE_MAP_VERTICES", 10)
    main(["check", str(EXAMPLES / "two_rooms.geojson"), "--json"])
    assert "may take a while" in capsys.readouterr().err


def test_markov_says_what_it_explores(capsys: pytest.CaptureFixture[str],
                                      monkeypatch: pytest.MonkeyPatch) -> None:
    """On a terminal only (issue 23: progress only on a terminal, everywhere)."""
    from trisearch.cli import progress

    assert main(["markov", "--example", "path-3", "--no-storm", "--json"]) in (0, 1)
    assert capsys.readouterr().err == ""
    monkeypatch.setattr(progress, "_stderr_is_terminal", lambda: True)
    assert main(["markov", "--example", "path-3", "--no-storm", "--json"]) in (0, 1)
    assert "at most 200000 states, 120 s" in capsys.readouterr().err


# -- found by `python benchmarks/fuzz.py` (10^5 inputs, seed 2026) ---------------------------
def test_trace_with_a_huge_version_is_one_bounded_line(good_trace: list[dict], tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]
                                                       ) -> None:
    lines = json.loads(json.dumps(good_trace))
    lines[0]["version"] = "x" * 5000
    p = tmp_path / "t.jsonl"
    p.write_text("\n".join(json.dumps(d) for d in lines) + "\n")
    err = one_error_line(capsys, ["replay", str(p)], "version")
    assert len(err) < 500


def test_sqlite_error_with_newlines_is_one_line(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str],
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    import trisearch.sweep.store as store

    def broken(*a: object, **k: object) -> None:
        raise sqlite3.DatabaseError("malformed database schema (\nsqlite_autoindex_meta_1)")

    monkeypatch.setattr(store.sqlite3, "connect", broken)
    one_error_line(capsys, ["compare", "--builtin", "paper-fig1", "--runs", "1", "--robots", "1",
                            "--algorithms", "s3", "--db", str(tmp_path / "d.sqlite"),
                            "--no-progress"], "malformed database schema")
