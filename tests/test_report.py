"""``trisearch report``: both files written, offline, every section, warnings, exact coverage."""

from __future__ import annotations

import html as html_lib
import json
import math
import re
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
import shapely
from shapely import affinity
from shapely.geometry import Point

from trisearch.algorithm import World, simulate
from trisearch.maps import load_builtin
from trisearch.params import Params
from trisearch.report.build import MANIFEST, SECTIONS
from trisearch.report.coverage import DISC_EDGES, DiscCache, coverage_curve

ROOT = Path(__file__).resolve().parent.parent

#: A 1 m wide strip of six vertices: it breaks Ass. 2.4 (and 2.8 at its corners) on purpose,
#: and is small enough for the exact Markov chain.
STRIP = {
    "type": "FeatureCollection",
    "trisearch": {"name": "narrow-strip", "units": "m", "grid": {"origin": [0.0, 0.0]}},
    "features": [
        {"type": "Feature", "properties": {"role": "area"},
         "geometry": {"type": "Polygon", "coordinates": [[[-0.5, -0.5], [5.5, -0.5],
                                                          [5.5, 0.5], [-0.5, 0.5],
                                                          [-0.5, -0.5]]]}},
        {"type": "Feature", "properties": {"role": "start"},
         "geometry": {"type": "MultiPoint", "coordinates": [[5.0, 0.0], [4.0, 0.0]]}},
        {"type": "Feature", "properties": {"role": "target"},
         "geometry": {"type": "Point", "coordinates": [0.3, 0.2]}},
    ],
}


def cli(argv: list[str]) -> int:
    """``trisearch ARGV`` through the real entry point (with ``report`` registered)."""
    import trisearch.cli.main as entry

    subs = entry.SUBCOMMANDS if "report" in entry.SUBCOMMANDS else (*entry.SUBCOMMANDS,
                                                                    "report")
    with mock.patch.object(entry, "SUBCOMMANDS", subs):
        return entry.main(argv)


def strip_map(tmp: Path) -> Path:
    path = tmp / "strip.geojson"
    path.write_text(json.dumps(STRIP), encoding="utf-8")
    return path


def small_report(tmp: Path, *, failing: bool = True, extra: list[str] | None = None) -> Path:
    """A fast report: the failing strip (exact Markov) or paper-fig1 with one short run each."""
    out = tmp / ("strip-report" if failing else "fig1-report")
    if failing:
        argv = ["report", str(strip_map(tmp)), "--robots", "1,2", "--seeds", "2"]
    else:
        argv = ["report", "--builtin", "paper-fig1", "--robots", "2", "--algorithms", "s3",
                "--seeds", "1", "--situation", "1", "--markov-max-seconds", "0.5"]
    code = cli([*argv, "--out", str(out), "--quiet", "--spec", str(ROOT / "spec"),
                "--verify-examples", "0", *(extra or [])])  # tests/test_report_verify.py
    assert code == 0
    return out


@pytest.fixture(scope="module")
def strip_report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return small_report(tmp_path_factory.mktemp("strip"), failing=True)


@pytest.fixture(scope="module")
def fig1_report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tmp = tmp_path_factory.mktemp("fig1")
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(tmp)  # no reports/verification.json here: the page must say there is none
        return small_report(tmp, failing=False)


def test_writes_html_markdown_and_images(strip_report: Path) -> None:
    html = (strip_report / "index.html").read_text(encoding="utf-8")
    md = (strip_report / "report.md").read_text(encoding="utf-8")
    assert html.startswith("<!DOCTYPE html>") and "</html>" in html
    pics = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    assert len(pics) >= 5
    for p in pics:
        assert not p.startswith(("http:", "https:", "/")), p
        assert (strip_report / p).is_file(), p
    assert html.count("<img ") == len(pics)
    summary = json.loads((strip_report / MANIFEST).read_text())
    assert summary["assumptions_hold"] is False
    assert not list(strip_report.parent.glob(".*tmp-*")), "temporary build left behind"


def test_html_is_self_contained(strip_report: Path) -> None:
    html = (strip_report / "index.html").read_text(encoding="utf-8")
    refs = re.findall(r'\b(?:src|href)\s*=\s*"([^"]*)"', html, flags=re.I)
    assert refs
    external = [r for r in refs if re.match(r"(?i)^(https?:)?//", r)]
    assert not external, external
    srcs = re.findall(r'\bsrc\s*=\s*"([^"]*)"', html, flags=re.I)
    assert srcs and all(s.startswith("data:image/png;base64,") for s in srcs)
    players = re.findall(r'<iframe class="player"[^>]*\bsrcdoc="([^"]*)"', html)
    assert players, "no run player embedded"
    for doc in players:  # each player is a whole page, inline script, no network
        page = html_lib.unescape(doc)
        assert page.startswith("<!DOCTYPE html>") and "<script>" in page
        assert not re.search(r"(?i)\b(?:src|href)\s*=\s*[\"']?(?:https?:)?//", page)
    outside = re.sub(r'srcdoc="[^"]*"', "", html)
    assert "<script" not in outside.lower(), "the page's own markup has a script"
    assert "<link" not in html.lower()
    assert "@import" not in html and "url(" not in html


def test_every_section_is_present(strip_report: Path, fig1_report: Path) -> None:
    for rep in (strip_report, fig1_report):
        html = (rep / "index.html").read_text(encoding="utf-8")
        md = (rep / "report.md").read_text(encoding="utf-8")
        for sid, title in SECTIONS:
            assert f'<h2 id="{sid}">{title}</h2>' in html, sid
            assert f"\n## {title}\n" in md, title
        for sub in ("Property runs", "Exact (Markov) and statistical results",
                    "Spec traceability"):
            assert f">{sub}</h3>" in html and f"### {sub}" in md


def test_failing_map_renders_with_the_warning_on_top(strip_report: Path) -> None:
    html = (strip_report / "index.html").read_text(encoding="utf-8")
    warn = html.find('class="warning"')
    assert 0 < warn < html.find('<h2 id="summary">')
    assert "Ass. 2.4" in html[warn:html.find("</div>", warn)]
    md = (strip_report / "report.md").read_text(encoding="utf-8")
    assert md.index("**Warning.**") < md.index("## Summary")
    assert "VIOLATED" in html


def test_passing_map_has_no_warning(fig1_report: Path) -> None:
    html = (fig1_report / "index.html").read_text(encoding="utf-8")
    assert 'class="warning"' not in html
    assert "10/10 hold" in html  # 2.1-2.8, coverage and our M.1


def test_exact_markov_on_a_small_map(strip_report: Path) -> None:
    summary = json.loads((strip_report / MANIFEST).read_text())
    assert summary["exact"]["available"]
    res = summary["exact"]["results"]["s3,1"]
    assert res["exact"]["absorbing_with_probability_1"] is True
    # one robot at x = 5 walking a 6-vertex path to its end: exactly 5 loops
    assert res["exact"]["expected_loops"] == pytest.approx(5.0)
    if summary["exact"]["storm"]:
        assert res["storm"]["expected_loops"] == pytest.approx(5.0, abs=1e-6)


def test_too_large_chain_falls_back_to_statistics(fig1_report: Path) -> None:
    summary = json.loads((fig1_report / MANIFEST).read_text())
    res = summary["exact"]["results"]["s3,2"]
    assert "too_large" in res
    stats = summary["statistics"]["s3,2"]
    assert stats["n"] == 1 and stats["mean_loops"] > 0
    html = (fig1_report / "index.html").read_text(encoding="utf-8")
    assert "too large" in html and "Monte Carlo" in html


def test_missing_verification_is_said_plainly(fig1_report: Path) -> None:
    html = (fig1_report / "index.html").read_text(encoding="utf-8")
    assert "No verification record" in html
    assert "trisearch verify --json-out reports/verification.json" in html


def test_verification_record_and_counterexample_links(tmp_path: Path) -> None:
    cx = tmp_path / "reports" / "counterexamples" / "cx-1"
    cx.mkdir(parents=True)
    record = {
        "profile": "ci", "started": "2026-01-01T00:00:00Z", "duration_s": 1.5,
        "code_version": "0.1.0", "command": "trisearch verify --json-out v.json",
        "tests": [
            {"nodeid": "properties/test_collisions.py::test_discrete_collision_free",
             "spec": ["§3.1 step 4"], "outcome": "failed", "duration_s": 0.5, "examples": 7,
             "failed_examples": 1, "counterexamples": [str(cx)]},
            {"nodeid": "properties/test_completeness.py::test_all_found",
             "spec": ["Theorem 3.1"], "outcome": "passed", "duration_s": 1.0, "examples": 40,
             "failed_examples": 0, "counterexamples": []},
        ]}
    vpath = tmp_path / "v.json"
    vpath.write_text(json.dumps(record))
    out = small_report(tmp_path, failing=True, extra=["--verification", str(vpath)])
    html = (out / "index.html").read_text(encoding="utf-8")
    assert "test_discrete_collision_free" in html and "1 failed" in html
    hrefs = re.findall(r'href="([^"#][^"]*)"', html)
    assert hrefs and (out / hrefs[0]).resolve() == cx.resolve()
    summary = json.loads((out / MANIFEST).read_text())
    spec = {row["id"]: row for row in summary["spec"]}
    assert spec["§3.1 step 4"]["verdict"] == "FAILED"
    assert spec["Theorem 3.1"]["verdict"] in ("passed", "partly skipped")
    assert (out / "images" / "properties.png").is_file()


def test_coverage_is_monotone_and_exact() -> None:
    m, p = load_builtin("paper-fig1"), Params()
    world = World.build(m, p, robots=3)
    run = simulate(None, algorithm="s3", robots=3, situation=1, seed=2, world=world)
    curve = coverage_curve(run, DiscCache(m, p, world.grid), checkpoints=25,
                           moments=(0.3,))
    assert np.all(np.diff(curve.loops) >= 0)
    assert np.all(np.diff(curve.fraction) >= -1e-12)
    assert curve.loops[0] == 0 and curve.loops[-1] == run.loops
    free = m.free_space

    def independent(loop: int) -> float:
        """Fresh union of circumscribed 64-gons around the vertices stood on up to loop."""
        seen = {v for rec in run.records[:loop + 1] for v in rec.positions}
        rr = p.r_st / math.cos(math.pi / DISC_EDGES)
        discs = []
        for v in seen:
            x, y = world.grid.point(v)
            d = Point(x, y).buffer(rr, quad_segs=DISC_EDGES // 4)
            discs.append(affinity.rotate(d, 180.0 / DISC_EDGES, origin=(x, y)))
        return shapely.union_all(discs).intersection(free).area / free.area

    end = independent(run.loops)
    assert curve.final == pytest.approx(end, abs=1e-9)
    assert 0.3 < curve.final < 1.0  # situation I stops before everything is seen
    # the true discs lie between inscribed and circumscribed polygons
    seen = {v for path in run.paths for v in path}
    inscribed = shapely.union_all([Point(world.grid.point(v)).buffer(p.r_st, quad_segs=256)
                                   for v in seen]).intersection(free).area / free.area
    assert inscribed <= curve.final + 1e-9 and curve.final - inscribed < 2e-3
    # checkpoints and thresholds are exact too
    for lp, frac in list(zip(curve.loops, curve.fraction, strict=True))[::7]:
        assert frac == pytest.approx(independent(int(lp)), abs=1e-9)
    k = curve.reach[0.5]
    assert k is not None and independent(k) >= 0.5 - 1e-9 > independent(k - 1)
    assert list(curve.snapshots) == sorted({round(0.3 * run.loops), run.loops})


def test_full_exploration_reaches_full_coverage() -> None:
    m, p = load_builtin("paper-fig1"), Params()
    run = simulate(m, p, algorithm="s3", robots=3, situation=2, seed=0)
    curve = coverage_curve(run, DiscCache(m, p, run.grid))
    assert curve.final == pytest.approx(1.0, abs=1e-9)
    assert curve.reach[1.0] is not None and curve.reach[1.0] <= run.loops


def test_rerun_replaces_an_earlier_report_and_nothing_else(tmp_path: Path) -> None:
    out = small_report(tmp_path, failing=True)
    first = (out / "index.html").stat().st_mtime_ns
    small_report(tmp_path, failing=True)  # only our own files there: replaced without --force
    assert (out / "index.html").stat().st_mtime_ns >= first
    (out / "thesis.tex").write_text("mine")  # a file trisearch did not write (issue 14)
    argv = ["report", str(strip_map(tmp_path)), "--robots", "1,2", "--seeds", "2", "--out",
            str(out), "--quiet", "--spec", str(ROOT / "spec")]
    assert cli(argv) == 2
    assert (out / "thesis.tex").read_text() == "mine"
    small_report(tmp_path, failing=True, extra=["--force"])
    assert (out / "thesis.tex").read_text() == "mine" and (out / "index.html").is_file()


def test_error_mid_build_leaves_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                                       ) -> None:
    from trisearch.report import figures

    def boom(*a: object, **k: object) -> None:
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(figures, "coverage_figure", boom)
    out = tmp_path / "rep"
    with pytest.raises(RuntimeError):
        cli(["report", str(strip_map(tmp_path)), "--out", str(out), "--quiet",
             "--robots", "1", "--seeds", "1"])
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["strip.geojson"]


@pytest.mark.parametrize("bad", [
    ["--robots", "0"],
    ["--robots", "x"],
    ["--robots", "3"],  # the strip has two start places
    ["--algorithms", "s9"],
    ["--seeds", "0"],
    ["--moments", "1.5"],
    ["--verification", "/nonexistent/v.json"],
    ["--verification", "@BADJSON"],
    ["--spec", "/nonexistent/spec"],
    ["--r-st", "-1"],
    ["--config", "/nonexistent/params.toml"],
])
def test_bad_input_exits_2_and_writes_nothing(tmp_path: Path, bad: list[str],
                                              capsys: pytest.CaptureFixture[str]) -> None:
    if "@BADJSON" in bad:
        (tmp_path / "bad.json").write_text("{not json")
        bad = [b.replace("@BADJSON", str(tmp_path / "bad.json")) for b in bad]
    out = tmp_path / "rep"
    code = cli(["report", str(strip_map(tmp_path)), "--out", str(out), "--quiet", *bad])
    assert code == 2
    err = capsys.readouterr().err
    assert "error" in err and "Traceback" not in err
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_bad_map_and_out_exit_2(tmp_path: Path) -> None:
    assert cli(["report", str(tmp_path / "nope.geojson"), "--out", str(tmp_path / "r")]) == 2
    (tmp_path / "afile").write_text("x")  # --out creates missing parents, not under a file
    assert cli(["report", "--builtin", "paper-fig1", "--out",
                str(tmp_path / "afile" / "such" / "dir")]) == 2
    busy = tmp_path / "busy"
    busy.mkdir()
    (busy / "thesis.tex").write_text("precious")
    assert cli(["report", str(strip_map(tmp_path)), "--out", str(busy), "--quiet"]) == 2
    assert (busy / "thesis.tex").read_text() == "precious"
    assert cli(["report", "--out", str(tmp_path / "r")]) == 2  # no map at all


def test_counterexample_links_relative_counted_and_no_temporary_path(tmp_path: Path) -> None:
    from trisearch.report.sections import _counterexample_links

    root = tmp_path / "repo"
    (root / "reports" / "counterexamples" / "kept-1").mkdir(parents=True)
    out = root / "reports" / "some-report"
    out.mkdir(parents=True)
    seen: list[str] = []
    temporary = tmp_path / "pytest-of-x" / "kept-3"
    temporary.mkdir(parents=True)  # exists on this machine, outside the repository
    links = _counterexample_links(["reports/counterexamples/kept-1",
                                   "reports/counterexamples/gone-2", str(temporary),
                                   "/tmp/pytest-of-x/test_0/gone-4"], root, out, seen,
                                  expected=True)
    text = " ".join(str(getattr(x, "href", x)) for x in links)
    assert "../counterexamples/kept-1" in text  # relative to the report
    assert "1 less shrunk, replaced" in text and "2 in a temporary directory" in text
    assert "pytest-of-x" not in text and "(missing)" not in text
    assert seen == ["reports/counterexamples/kept-1"]
