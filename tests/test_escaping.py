"""Issue 23: no markup from a map name.  Outputs are parsed as a browser and a CommonMark
viewer would: html5lib (the WHATWG HTML parsing algorithm) and markdown-it-py (CommonMark, with
GFM tables), with hostile names in every user-controlled place."""

from __future__ import annotations

import json
import math
from pathlib import Path

import html5lib
import pytest
from markdown_it import MarkdownIt

from trisearch.algorithm import simulate
from trisearch.errors import InputError
from trisearch.io.escape import finite_json, md_code, md_fence, md_text, script_json
from trisearch.maps import load_builtin
from trisearch.plotting.movie import movie_from_result
from trisearch.plotting.player import player_html
from trisearch.report.page import (
    Code,
    CodeBlock,
    Figure,
    Heading,
    Link,
    Para,
    Status,
    Table,
    render_markdown,
)

NS = "{http://www.w3.org/1999/xhtml}"

HOSTILE = [
    "</script><script>alert(1)</script>",
    "<!--<script>",
    "a`b``c```d",
    "`leading and trailing`",
    "<img src=x onerror=alert(1)>",
    "*bold* _em_ [link](javascript:alert(1)) | pipe | ![i](x)",
    "# heading\n- list\n> quote\n```\nfence",
    "&lt;not an entity&gt; &amp; \\ backslash",
    "\u2028line\u2029sep",
    "__DATA__ __SCRIPT__ __TITLE__",
    "    four blanks: an indented code block at a line's start",
    "\t| tab | then a table row",
]


def _markdown_html(text: str) -> str:
    return MarkdownIt("commonmark").enable("table").render(text)


def _tree(markup: str):  # noqa: ANN202 - an ElementTree element
    return html5lib.parse(markup, namespaceHTMLElements=True)


def _tags(markup: str) -> set[str]:
    return {el.tag.replace(NS, "") for el in _tree(markup).iter() if isinstance(el.tag, str)}


def _text(markup: str) -> str:
    return "".join(_tree(markup).itertext())


@pytest.mark.parametrize("name", HOSTILE)
def test_markdown_text_is_literal(name: str) -> None:
    rendered = _markdown_html(f"Map {md_text(name)} here\n")
    assert _tags(rendered) <= {"html", "head", "body", "p"}, rendered
    want = " ".join(name.replace("\u2028", " ").replace("\u2029", " ").split())
    assert want in " ".join(_text(rendered).split())


@pytest.mark.parametrize("name", HOSTILE)
def test_markdown_code_span_is_one_literal_span(name: str) -> None:
    for table in (False, True):
        body = md_code(name, table=table)
        src = f"| a |\n| --- |\n| {body} |\n" if table else f"x {body} y\n"
        rendered = _markdown_html(src)
        codes = [el for el in _tree(rendered).iter(f"{NS}code")]
        assert len(codes) == 1, rendered
        assert not _tags(rendered) & {"script", "img", "a", "em", "strong", "h1", "ul"}
        want = " ".join(name.replace("\u2028", " ").replace("\u2029", " ").split())
        assert " ".join("".join(codes[0].itertext()).split()) == want


def test_markdown_fence_cannot_be_closed_from_inside() -> None:
    text = "before\n```\n</script><script>alert(1)</script>\n````\nafter"
    rendered = _markdown_html(md_fence(text) + "\n\nnext paragraph\n")
    pres = list(_tree(rendered).iter(f"{NS}pre"))
    assert len(pres) == 1 and "".join(pres[0].itertext()).rstrip("\n") == text
    assert "script" not in _tags(rendered)


@pytest.mark.parametrize("name", HOSTILE)
def test_report_markdown_twin_renders_no_markup_from_a_name(name: str) -> None:
    blocks = [Heading(1, f"trisearch report: {name}", "top"),
              Para([f"Map {name}", Code(name), Status(name, False)]),
              Figure("images/map.png", f"map {name}", [f"caption {name}"], [f"cmd {name}"]),
              Table(["check", name], [[Code(name), name], [Link(name, f"dirs/{name}"), "x"]],
                    caption=[name]),
              CodeBlock(f"trisearch report {name}")]
    rendered = _markdown_html(render_markdown(blocks))
    allowed = {"html", "head", "body", "h1", "p", "code", "strong", "img", "em", "pre", "table",
               "thead", "tbody", "tr", "th", "td", "a"}
    assert _tags(rendered) <= allowed, _tags(rendered) - allowed
    tree = _tree(rendered)
    assert len(list(tree.iter(f"{NS}img"))) == 1  # the figure, and nothing from the name
    hrefs = [a.get("href") for a in tree.iter(f"{NS}a")]
    assert len(hrefs) == 1 and hrefs[0].startswith("dirs/")
    h1 = "".join(next(tree.iter(f"{NS}h1")).itertext())
    assert h1.startswith("trisearch report: ") and len(list(tree.iter(f"{NS}h1"))) == 1


def test_script_json_survives_the_html_parser() -> None:
    value = {"title": " ".join(HOSTILE), "n": [1, 2.5]}
    page = f'<!DOCTYPE html><script id="d" type="application/json">{script_json(value)}' \
           f"</script><script>var ok = 1;</script>"
    scripts = list(_tree(page).iter(f"{NS}script"))
    assert len(scripts) == 2 and scripts[1].text == "var ok = 1;"
    assert json.loads(scripts[0].text) == value
    with pytest.raises(ValueError):
        script_json({"x": math.nan})


def test_finite_json_names_what_it_nulled() -> None:
    out, bad = finite_json({"a": [1.0, math.inf], "b": {"c": math.nan}, "d": "nan"})
    assert out == {"a": [1.0, None], "b": {"c": None}, "d": "nan"}
    assert bad == ["$.a[1]", "$.b.c"]


@pytest.mark.parametrize("name", HOSTILE[:3] + HOSTILE[-2:])
def test_player_survives_a_hostile_map_name(name: str) -> None:
    m = load_builtin("paper-fig1")
    m = m.with_(name=name)
    page = player_html(movie_from_result(simulate(m, robots=2, max_loops=3), m), m)
    tree = _tree(page)
    scripts = list(tree.iter(f"{NS}script"))
    assert len(scripts) == 2, "the map name ended or swallowed a script element"
    data = json.loads(scripts[0].text)
    assert data["title"].startswith(name)
    code = (Path(__file__).resolve().parent.parent / "trisearch" / "plotting" / "player.js"
            ).read_text(encoding="utf-8")
    assert scripts[1].text == code
    assert "".join(next(tree.iter(f"{NS}title")).itertext()) == f"trisearch replay: {name}"


def test_player_refuses_a_non_finite_number() -> None:
    import dataclasses

    m = load_builtin("paper-fig1")
    movie = movie_from_result(simulate(m, robots=2, max_loops=3), m)
    frame = dataclasses.replace(movie.loops[0], duration=math.nan)
    movie.loops[0] = frame
    with pytest.raises(InputError, match="not finite"):
        player_html(movie, m)


# -- end to end: report and compare on a map whose name is hostile ---------------------------
EVIL = "</script><script>alert(1)</script> <!--<script> a`b``c | *x* [l](javascript:x)"


@pytest.fixture(scope="module")
def evil_outputs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from test_report import STRIP

    from trisearch.cli.main import main

    tmp = tmp_path_factory.mktemp("evil")
    doc = json.loads(json.dumps(STRIP))
    doc["trisearch"]["name"] = EVIL
    doc["features"][0]["properties"]["name"] = EVIL
    path = tmp / "evil`<b>.geojson"
    path.write_text(json.dumps(doc), encoding="utf-8")
    assert main(["report", str(path), "--out", str(tmp / "rep"), "--robots", "1", "--seeds",
                 "1", "--algorithms", "s3", "--quiet", "--spec",
                 str(Path(__file__).resolve().parent.parent / "spec")]) == 0
    assert main(["compare", str(path), "--out", str(tmp / "cmp"), "--robots", "1", "--runs",
                 "1", "--algorithms", "s3", "--engine", "reference", "--db",
                 str(tmp / "c.sqlite"), "--quiet"]) == 0
    return tmp


def test_report_page_and_players_parse_with_the_name_as_text(evil_outputs: Path) -> None:
    page = (evil_outputs / "rep" / "index.html").read_text(encoding="utf-8")
    tree = _tree(page)
    assert not list(tree.iter(f"{NS}script")), "the report page itself has no script"
    assert EVIL in "".join(next(tree.iter(f"{NS}h1")).itertext())
    frames = list(tree.iter(f"{NS}iframe"))
    assert frames
    for frame in frames:
        inner = _tree(frame.get("srcdoc"))
        scripts = list(inner.iter(f"{NS}script"))
        assert len(scripts) == 2 and json.loads(scripts[0].text)["title"].startswith(EVIL)
        assert "trisearchPlayer" in scripts[1].text


def test_report_markdown_renders_the_name_as_text(evil_outputs: Path) -> None:
    md = (evil_outputs / "rep" / "report.md").read_text(encoding="utf-8")
    rendered = _markdown_html(md)
    tree = _tree(rendered)
    assert "script" not in _tags(rendered)
    assert all(not (a.get("href") or "").startswith("javascript") for a in tree.iter(f"{NS}a"))
    h1 = list(tree.iter(f"{NS}h1"))
    assert len(h1) == 1 and "".join(h1[0].itertext()) == f"trisearch report: {EVIL}"


def test_compare_readme_renders_the_name_as_one_code_span(evil_outputs: Path) -> None:
    rendered = _markdown_html((evil_outputs / "cmp" / "README.md").read_text(encoding="utf-8"))
    tree = _tree(rendered)
    assert "script" not in _tags(rendered)
    h1 = next(tree.iter(f"{NS}h1"))
    codes = list(h1.iter(f"{NS}code"))
    assert len(codes) == 1 and "".join(codes[0].itertext()) == EVIL
    json.loads((evil_outputs / "cmp" / "summary.json").read_text(),  # strict JSON: no NaN
               parse_constant=lambda c: pytest.fail(f"non-finite {c} in summary.json"))
