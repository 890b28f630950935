"""``trisearch check`` end to end: exit codes, JSON, picture, and bad input (exit 2, one line)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from trisearch.cli.main import main

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_paper_fig1_json_has_all_ten_results(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "check", "--builtin", "paper-fig1", "--json")
    results = json.loads(out)
    assert [r["id"] for r in results] == [f"2.{n}" for n in range(1, 9)] + ["coverage", "M.1"]
    for r in results:
        assert set(r) >= {"id", "holds", "measured", "required", "witnesses", "detail"}
        assert isinstance(r["holds"], bool)
    assert code == (0 if all(r["holds"] for r in results) else 1)


class _CountingOut:
    """A stdout that counts its write calls (each one a system call when unbuffered)."""

    def __init__(self) -> None:
        self.parts: list[str] = []

    def write(self, text: str) -> int:
        self.parts.append(text)
        return len(text)

    def flush(self) -> None:
        pass


@pytest.mark.parametrize("extra", [[], ["--suggest"]])
def test_json_is_written_in_one_piece(extra: list[str], monkeypatch: pytest.MonkeyPatch
                                      ) -> None:
    """``check --json`` writes its text at once, not piece by piece as json.dump does (10^6
    writes on the speckle map, each a system call under PYTHONUNBUFFERED: issue 23)."""
    out = _CountingOut()
    monkeypatch.setattr(sys, "stdout", out)
    main(["check", "--builtin", "corridor", "--json", "--quiet", *extra])
    text = "".join(out.parts)
    assert text.endswith("\n") and json.loads(text)
    assert len(out.parts) <= 2  # the text and its newline


def test_violation_exits_1_and_plot_is_written(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    png = tmp_path / "v.png"
    # r_c below 2a + e violates Ass. 2.7
    code, out, _ = run_cli(capsys, "check", str(EXAMPLES / "two_rooms.geojson"), "--r-c", "1.0",
                           "--plot", str(png))
    assert code == 1
    assert "2.7" in out and "violated" in out
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _write(tmp_path: Path, name: str, text: str) -> str:
    p = tmp_path / name
    p.write_text(text)
    return str(p)


SQUARE = '{"type": "Feature", "properties": {"role": "area"}, "geometry": {"type": "Polygon", ' \
         '"coordinates": [[[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]]}}'


def _fc(*features: str) -> str:
    return '{"type": "FeatureCollection", "features": [' + ", ".join(features) + "]}"


def _ob(x0: float, y0: float, x1: float, y1: float) -> str:
    return ('{"type": "Feature", "properties": {"role": "obstacle"}, "geometry": {"type": '
            f'"Polygon", "coordinates": [[[{x0}, {y0}], [{x1}, {y0}], [{x1}, {y1}], [{x0}, {y1}], '
            f'[{x0}, {y0}]]]}}}}')


BAD_INPUTS = {
    "unparsable": ("m.geojson", "{oops", [], "not valid JSON"),
    "self-intersecting": ("m.wkt", "area POLYGON ((0 0, 10 10, 10 0, 0 10, 0 0))", [],
                          "invalid polygon"),
    "empty polygon": ("m.wkt", "area POLYGON EMPTY", [], "empty"),
    "overlapping obstacles": ("m.geojson", _fc(SQUARE, _ob(1, 1, 3, 3), _ob(2, 2, 4, 4)), [],
                              "overlap"),
    "nan": ("m.geojson", _fc(SQUARE.replace("[10, 0]", "[NaN, 0]")), [], "NaN"),
    "zero range": ("m.geojson", _fc(SQUARE), ["--r-st", "0"], "r_st must be > 0"),
    "negative range": ("m.geojson", _fc(SQUARE), ["--r-c", "-2"], "r_c must be > 0"),
    "degrees": ("m.geojson", _fc(SQUARE.replace("10", "0.001")), [], "degrees"),
    "too many vertices": ("m.geojson", _fc(SQUARE), ["--max-vertices", "10"], "limit 10"),
    "missing image": ("m.yaml", "image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                      "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n", [], "nothere"),
    "unknown format": ("m.txt", "x", [], "unknown map format"),
}


@pytest.mark.parametrize("case", sorted(BAD_INPUTS))
def test_bad_input_exits_2_with_one_line(
    case: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    name, text, flags, message = BAD_INPUTS[case]
    path = _write(tmp_path, name, text)
    code, out, err = run_cli(capsys, "check", path, *flags)
    assert code == 2, (case, out, err)
    assert err.count("\n") == 1 and err.startswith("trisearch check: error:"), err
    assert message in err, err
    assert "Traceback" not in err and out == ""


def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert run_cli(capsys, "check")[0] == 2  # neither MAP nor --builtin
    assert run_cli(capsys, "check", "x.geojson", "--builtin", "paper-fig1")[0] == 2
    assert main(["check", "--builtin", "no-such-map"]) == 2  # usage errors: returned
    assert main(["check", "--builtin", "paper-fig1", "--r-st", "abc"]) == 2


def test_missing_file_and_no_half_written_plot(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    png = tmp_path / "p.png"
    code, _, err = run_cli(capsys, "check", str(tmp_path / "nope.geojson"), "--plot", str(png))
    assert code == 2 and "no such file" in err
    assert not png.exists()
    code, _, err = run_cli(capsys, "check", "--builtin", "paper-fig1", "--plot",
                           str(tmp_path / "no" / "dir" / "p.png"))
    assert code == 2 and "does not exist" in err


def test_console_script_help_teaches() -> None:
    out = subprocess.run([sys.executable, "-m", "trisearch.cli.main", "check", "--help"],
                         capture_output=True, text=True, check=True).stdout
    for word in ("--builtin", "--json", "--plot", "--r-safe", "exit status", "examples"):
        assert word in out


@pytest.mark.parametrize("argv,message", [
    (["run", "--builtin", "paper-fig1", "--max-loops", "0"], "--max-loops must be >= 1"),
    (["run", "--builtin", "paper-fig1", "--trace", "/nonexistent/dir/t.jsonl"],
     "does not exist"),
    (["run", "--builtin", "paper-fig1", "--trace", "/tmp"], "is a directory"),
    (["run", "--builtin", "paper-fig1", "--plot", "/nonexistent/dir/p.png"], "does not exist"),
    (["markov", "--example", "path-3", "--no-storm", "--drn", "/nonexistent/x.drn"],
     "does not exist"),
    (["compare", "--builtin", "paper-fig1", "--algorithms", "s3", "--robots", "1", "--runs",
      "1", "--max-loops", "0", "--no-progress", "--db", "/tmp/never-written.sqlite"],
     "--max-loops must be >= 1"),
])
def test_other_commands_bad_input_exit_2(argv: list[str], message: str,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert "Traceback" not in err


@pytest.mark.parametrize("text,message", [
    ('{"type": "FeatureCollection", "features": [1]}', "Feature object"),
    ('{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": [1], '
     '"geometry": null}]}', "'properties' must be an object"),
    (_fc(SQUARE).replace('{"type": "FeatureCollection",',
                         '{"type": "FeatureCollection", "trisearch": {"grid": [1]},'),
     "trisearch.grid must be an object"),
    (_fc(SQUARE).replace('{"type": "FeatureCollection",',
                         '{"type": "FeatureCollection", "trisearch": {"grid": {"origin": [1]}},'),
     "origin must be [x, y]"),
    (_fc(SQUARE).replace('{"type": "FeatureCollection",', '{"type": "FeatureCollection", '
                         '"trisearch": {"grid": {"orientation_deg": "x"}},'), "must be a number"),
    (_fc(SQUARE).replace('{"type": "FeatureCollection",', '{"type": "FeatureCollection", '
                         '"trisearch": {"grid": {"orientation_deg": 1e400}},'), "finite"),
    (_fc(SQUARE, '{"type": "Feature", "properties": {"role": "start"}, "geometry": '
                 '{"type": "Point", "coordinates": []}}'), "empty start point"),
])
def test_malformed_geojson_members_exit_2(text: str, message: str, tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(capsys, "check", _write(tmp_path, "m.geojson", text))
    assert code == 2 and message in err and err.count("\n") == 1, err


def test_collision_warning_when_ranges_break_the_assumptions(
        capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(capsys, "run", "--builtin", "paper-fig1", "--r-so", "0.5",
                             "--robots", "2", "--json")
    assert code == 0 and "warning: Ass. 2.5" in err
    json.loads(out)
