"""Hostile inputs for the edge: seeds, mutations, targets and the rule every input must obey.

The rule (issue 14): *every input either works or is refused with one line* -- an
:class:`~trisearch.errors.InputError` whose message is a single bounded line -- and never a
traceback, a hang over ``T`` seconds or memory over ``M``.  This module makes the inputs and
judges one attempt; ``tests/test_fuzz.py`` runs it under hypothesis on a small budget and
``python benchmarks/fuzz.py`` on a large one.

Inputs are seed files of every kind trisearch reads (GeoJSON, WKT and ROS YAML maps, PGM
images, TOML parameters, JSON Lines traces, counterexample ``run.json`` records, SQLite
stores), mutated structurally (a member replaced by a hostile value: a boolean, a 400-digit
integer, ``1e308``, NaN, a 5000-character string, a deep nest, an alias...) or byte by byte.

>>> import random, tempfile
>>> kind, data = "geojson", mutate("geojson", random.Random(1))
>>> judge(attempt(kind, data, tempfile.mkdtemp())).ok
True
"""

from __future__ import annotations

import contextlib
import copy
import functools
import json
import random
import signal
import sqlite3
import tempfile
import traceback
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from trisearch.errors import InputError

__all__ = ["KINDS", "Attempt", "Verdict", "attempt", "hostile_inputs", "judge", "mutate",
           "seeds", "time_limit"]

#: The kinds of input, each with its seed and its reader (issue 23 added the last three: the
#: ``trisearch:`` block of a ROS YAML, a trace drawn by ``replay --no-check`` without being
#: re-run, and map names that must land in the player and the Markdown as text).
KINDS = ("geojson", "wkt", "yaml", "pgm", "toml", "trace", "run", "store", "yaml-block",
         "drawn-trace", "named-map")

_SUFFIX = {"geojson": ".geojson", "wkt": ".wkt", "yaml": ".yaml", "pgm": ".pgm",
           "toml": ".toml", "trace": ".jsonl", "run": ".json", "store": ".sqlite",
           "yaml-block": ".yaml", "drawn-trace": ".jsonl", "named-map": ".geojson"}

_GEOJSON = {
    "type": "FeatureCollection",
    "trisearch": {"name": "fuzz", "units": "m", "grid": {"origin": [1.0, 1.0],
                                                         "orientation_deg": 0}},
    "features": [
        {"type": "Feature", "properties": {"role": "area", "name": "outer"},
         "geometry": {"type": "Polygon",
                      "coordinates": [[[0, 0], [8, 0], [8, 6], [0, 6], [0, 0]]]}},
        {"type": "Feature", "properties": {"role": "obstacle", "name": "pillar"},
         "geometry": {"type": "Polygon",
                      "coordinates": [[[4, 2.5], [5, 2.5], [5, 3.5], [4, 3.5], [4, 2.5]]]}},
        {"type": "Feature", "properties": {"role": "start"},
         "geometry": {"type": "MultiPoint", "coordinates": [[1.0, 1.0], [2.0, 1.0]]}},
        {"type": "Feature", "properties": {"role": "target"},
         "geometry": {"type": "Point", "coordinates": [6.5, 4.5]}},
    ],
}
_WKT = ("# fuzz seed\narea POLYGON ((0 0, 8 0, 8 6, 0 6, 0 0))\n"
        "obstacle POLYGON ((4 2.5, 5 2.5, 5 3.5, 4 3.5, 4 2.5))\n"
        "start MULTIPOINT ((1 1), (2 1))\ntarget POINT (6.5 4.5)\n")
_YAML = ("image: fuzz.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")
_YAML_BLOCK = _YAML + "trisearch:\n  starts: [[1.0, 1.0], [1.5, 1.0]]\n  targets: [[3.0, 2.0]]\n"
_PGM = b"P5\n8 6\n255\n" + bytes(([0] + [254] * 6 + [0]) * 6)
_RUN = {"property": "collision-free-discrete", "algorithm": "s3", "robots": 2, "situation": 1,
        "seed": 0, "failures": ["loop 3: robots 0 and 1 meet"], "loops": 5, "terminated": True}

#: Values that broke readers before (issue 14), put in place of any member.
_HOSTILE_VALUES: tuple[Any, ...] = (
    True, False, None, 0, -1, 10 ** 400, -(10 ** 30), 1e308, -1e308, 1e-320, 1e200, 1e300,
    float("nan"), float("inf"), "", "x" * 5000, "\ud800", "1e400", "NaN", [], {}, [[[[[]]]]],
    [0] * 5000, {"type": "Feature"}, [True, False], [1e300, 1e300], [[0, 0], [0, 0]],
    "builtin:paper-fig1", "../../etc/passwd", "/dev/zero",
    "</script><script>alert(1)</script>", "<!--<script>", "a`b``c```", "\u2028\u2029",
)

#: Pieces of names that mean something in HTML, Markdown or a <script> element.
_MARKUP = ("</script>", "<script>alert(1)</script>", "<!--", "-->", "<!--<script>", "`", "``",
           "```", "|", "*", "_", "[x](javascript:alert(1))", "![i](x)", "<img src=x onerror=1>",
           "&lt;", "&amp;", "\\", "\n# h\n", "\n- l", "\n> q", "\u2028", "\u2029", "__DATA__",
           "__SCRIPT__", "__TITLE__", "\"", "'", "<", ">", "&", " ", "\t", "x", "\ufffd")
_TOKENS: tuple[bytes, ...] = (
    b"[" * 1000, b"{" * 300, b"1" + b"0" * 400, b"9" * 4400, b"1e400", b"-1e309", b"NaN",
    b"Infinity", b"true", b"null", b'"\\ud800"', b"*a", b"&a ", b"\xff\xfe", b"\x00", b"{}",
    b"[]", b'"' + b"x" * 5000 + b'"', b"1e-320", b"-0", b",", b":", b"\n", b"- - - - - -",
    b"!!python/object:os.system", b"[a.b.c.d.e.f.g.h]", b"'''", b"POLYGON EMPTY",
    b"((((((((((", b"\r\n", b"\t", b"0x10", b"1_000", b"~", b"<<: *a",
)


def _json_text(obj: Any) -> str:
    return json.dumps(obj)


@functools.lru_cache(maxsize=1)
def _trace_seed() -> bytes:
    from trisearch.algorithm.loop import simulate
    from trisearch.algorithm.trace import trace_lines
    from trisearch.maps.geojson import loads_geojson

    m = loads_geojson(_json_text(_GEOJSON), source="fuzz seed")
    r = simulate(m, robots=2, seed=0, max_loops=30)
    return ("\n".join(trace_lines(r)) + "\n").encode()


@functools.lru_cache(maxsize=1)
def _store_seed() -> bytes:
    from trisearch.sweep.store import RunRow, SweepStore

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "s.sqlite"
        store = SweepStore(path, map_name="fuzz", map_hash="m", params_hash="p",
                           code_version="v")
        store.add(RunRow("s3", 1, 1, 0, 7, 10, 5.0, 0, 1, 0.5, True, 0.01))
        store.conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")
        store.close()
        return path.read_bytes()


def seeds() -> dict[str, bytes]:
    """One valid input of every kind."""
    from trisearch.params import Params

    return {"geojson": _json_text(_GEOJSON).encode(), "wkt": _WKT.encode(),
            "yaml": _YAML.encode(), "pgm": _PGM, "toml": Params().to_toml().encode(),
            "trace": _trace_seed(), "run": _json_text(_RUN).encode(), "store": _store_seed(),
            "yaml-block": _YAML_BLOCK.encode(), "drawn-trace": _trace_seed(),
            "named-map": _json_text(_GEOJSON).encode()}


# -- mutations ---------------------------------------------------------------------------------
def _mutate_bytes(data: bytes, rnd: random.Random) -> bytes:
    buf = bytearray(data)
    for _ in range(rnd.randint(1, 4)):
        op = rnd.randrange(6)
        at = rnd.randrange(len(buf) + 1)
        if op == 0 and buf:
            buf[min(at, len(buf) - 1)] = rnd.randrange(256)
        elif op == 1:
            del buf[at:at + rnd.randint(1, 64)]
        elif op == 2:
            buf[at:at] = rnd.choice(_TOKENS)
        elif op == 3 and buf:
            span = buf[at:at + rnd.randint(1, 200)]
            buf[at:at] = span * rnd.randint(1, 50)
        elif op == 4:
            del buf[at:]
        else:
            buf[at:at + rnd.randint(0, 8)] = rnd.choice(_TOKENS)
    return bytes(buf)


def _nodes(obj: Any, path: tuple = ()) -> Iterator[tuple]:
    yield path
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _nodes(v, (*path, k))
    elif isinstance(obj, list):
        for k, v in enumerate(obj[:50]):
            yield from _nodes(v, (*path, k))


def _replace(obj: Any, path: tuple, rnd: random.Random) -> Any:
    if not path:
        return copy.deepcopy(rnd.choice(_HOSTILE_VALUES))
    parent = obj
    for key in path[:-1]:
        parent = parent[key]
    key = path[-1]
    choice = rnd.randrange(4)
    if choice == 0 and isinstance(parent, dict):
        del parent[key]
    elif choice == 1 and isinstance(parent, dict):
        parent[f"{key}_"] = parent.pop(key)
    elif choice == 2:
        value = parent[key]
        parent[key] = str(value) if not isinstance(value, str) else [value]
    else:  # a copy: later mutations must never change the shared hostile values
        parent[key] = copy.deepcopy(rnd.choice(_HOSTILE_VALUES))
    return obj


def _mutate_tree(obj: Any, rnd: random.Random) -> Any:
    for _ in range(rnd.randint(1, 3)):
        paths = list(_nodes(obj))
        obj = _replace(obj, rnd.choice(paths), rnd)
    return obj


def _structural(kind: str, data: bytes, rnd: random.Random) -> bytes:
    """A member replaced, removed, renamed or retyped, in the file's own syntax."""
    import yaml

    if kind == "named-map":
        return json.dumps(_rename(json.loads(data), rnd)).encode("utf-8", "surrogatepass")
    if kind in ("geojson", "run"):
        return json.dumps(_mutate_tree(json.loads(data), rnd)).encode("utf-8", "surrogatepass")
    if kind in ("trace", "drawn-trace"):
        lines = [json.loads(ln) for ln in data.decode().splitlines()]
        k = rnd.choice([0, 0, len(lines) - 1, rnd.randrange(len(lines))])
        lines[k] = _mutate_tree(lines[k], rnd)
        if rnd.random() < 0.2:
            del lines[rnd.randrange(len(lines))]
        return "\n".join(json.dumps(x) for x in lines).encode("utf-8", "surrogatepass")
    if kind in ("yaml", "yaml-block"):
        doc = _mutate_tree(yaml.safe_load(data), rnd)
        text = yaml.safe_dump(doc, allow_unicode=False) if rnd.random() < 0.8 else (
            "a: &a [x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a]\n"
            "c: &c [*b, *b, *b, *b, *b, *b]\n" + data.decode().replace("[0.0, 0.0, 0.0]", "*c"))
        return text.encode("utf-8", "surrogatepass")
    if kind == "toml":
        lines = data.decode().splitlines()
        k = rnd.randrange(1, len(lines))
        key = lines[k].split("=")[0].strip()
        value = rnd.choice(("true", "nan", "inf", "-1", "1e308", "1e-308", "0", '"x"',
                            "1" + "0" * 400, "[1, 2]", "{a = 1}", "1979-05-27"))
        lines[k] = f"{key} = {value}"
        if rnd.random() < 0.2:
            lines.insert(0, "[" + ".".join(["t"] * rnd.randint(1, 3000)) + "]")
        return "\n".join(lines).encode()
    if kind == "store":
        return _mutate_store(data, rnd)
    if kind == "pgm":
        w, h = rnd.choice([(0, 0), (1, 1), (100000, 100000), (8, 6), (3, 2)])
        return f"P5\n{w} {h}\n{rnd.choice([1, 255, 65535, 70000])}\n".encode() + data[12:]
    return _mutate_bytes(data, rnd)


def _hostile_name(rnd: random.Random) -> str:
    return "".join(rnd.choice(_MARKUP) for _ in range(rnd.randint(1, 8)))


def _rename(doc: Any, rnd: random.Random) -> Any:
    """The map's name and its features' names made of markup pieces."""
    doc["trisearch"]["name"] = _hostile_name(rnd)
    for feat in doc["features"]:
        if rnd.random() < 0.5:
            feat["properties"]["name"] = _hostile_name(rnd)
    return doc


def _mutate_store(data: bytes, rnd: random.Random) -> bytes:
    sql = rnd.choice((
        "CREATE TRIGGER t AFTER INSERT ON runs BEGIN DELETE FROM meta; END;",
        "CREATE VIEW v AS SELECT 1;", "CREATE TABLE other (x);",
        "DROP TABLE runs; CREATE TABLE runs (a, b);", "UPDATE meta SET value = NULL;",
        "UPDATE runs SET loops = 'many';", "DELETE FROM meta;", "CREATE INDEX i ON runs (seed);",
        "UPDATE meta SET value = 'x' WHERE key = 'schema_version';",
    ))
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "s.sqlite"
        path.write_bytes(data)
        conn = sqlite3.connect(path)
        try:
            conn.executescript(sql)
            conn.commit()
        except sqlite3.Error:
            pass
        finally:
            conn.close()
        return path.read_bytes()


def mutate(kind: str, rnd: random.Random, seed: bytes | None = None) -> bytes:
    """A mutant of the seed of ``kind`` (structural or byte-level, as ``rnd`` decides)."""
    data = seeds()[kind] if seed is None else seed
    if rnd.random() < 0.5:
        try:
            return _structural(kind, data, rnd)
        except (ValueError, TypeError, KeyError, IndexError, UnicodeError, RecursionError):
            pass
    return _mutate_bytes(data, rnd)


def hostile_inputs() -> Any:
    """Hypothesis strategy of ``(kind, payload)`` pairs: mutants of every kind of input."""
    from hypothesis import strategies as st

    return st.tuples(st.sampled_from(KINDS), st.randoms(use_true_random=False)).map(
        lambda kr: (kr[0], mutate(kr[0], kr[1])))


# -- one attempt and its verdict ---------------------------------------------------------------
class _Hang(BaseException):
    """Raised by :func:`time_limit` in the main thread when the time is up."""


@contextlib.contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    """Raise :class:`_Hang` in the block after ``seconds`` (main thread, POSIX)."""
    def on_alarm(signum: int, frame: Any) -> None:
        raise _Hang(f"no answer within {seconds} s")

    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


@dataclass(frozen=True)
class Attempt:
    """What one input did: ``works``, ``refused`` (with the message) or ``crash``/``hang``."""

    kind: str
    outcome: str
    detail: str


@dataclass(frozen=True)
class Verdict:
    """Whether an attempt obeys the rule, and why not."""

    ok: bool
    reason: str


def _read_one(kind: str, path: Path) -> None:
    from trisearch.maps import load_map

    if kind in ("yaml", "yaml-block"):
        (path.parent / "fuzz.pgm").write_bytes(_PGM)
        load_map(path)
    elif kind == "drawn-trace":
        _draw_trace(path)
    elif kind == "named-map":
        _names_in_outputs(load_map(path))
    elif kind in ("geojson", "wkt"):
        load_map(path)
    elif kind == "pgm":
        yaml_path = path.with_name("fuzz-image.yaml")
        yaml_path.write_text(_YAML.replace("fuzz.pgm", path.name))
        load_map(yaml_path)
    elif kind == "toml":
        from trisearch.params import Params

        Params.from_toml(path)
    elif kind == "trace":
        from trisearch.algorithm.trace import read_trace

        read_trace(path)
    elif kind == "run":
        from trisearch.io.formats import loads_json
        from trisearch.io.read import read_text
        from trisearch.io.records import check_counterexample_run

        check_counterexample_run(loads_json(read_text(path), source=str(path)),
                                 source=str(path))
    elif kind == "store":
        from trisearch.sweep.store import SweepStore

        store = SweepStore(path, map_name="fuzz", map_hash="m", params_hash="p",
                           code_version="v")
        try:
            store.rows()
            store.done_keys()
        finally:
            store.close()
    else:  # pragma: no cover
        raise ValueError(f"unknown kind {kind!r}")


def _draw_trace(path: Path) -> None:
    """What ``replay --no-check --html`` does with a trace: draw it, re-running nothing."""
    from trisearch.maps.geojson import loads_geojson
    from trisearch.plotting.movie import movie_from_trace
    from trisearch.plotting.player import player_html

    m = loads_geojson(_json_text(_GEOJSON), source="fuzz seed")
    player_html(movie_from_trace(path, m), m)


def _names_in_outputs(search_map: Any) -> None:
    """The map's names must land as text: the player page keeps its two script elements and
    its JSON; the Markdown twin renders no element from a name (raises AssertionError)."""
    import html5lib
    from markdown_it import MarkdownIt

    from trisearch.algorithm.loop import simulate
    from trisearch.plotting.movie import movie_from_result
    from trisearch.plotting.player import player_html
    from trisearch.report.page import Code, Heading, Para, Table, render_markdown

    ns = "{http://www.w3.org/1999/xhtml}"
    page = player_html(movie_from_result(simulate(search_map, robots=2, max_loops=2),
                                         search_map), search_map)
    scripts = list(html5lib.parse(page).iter(f"{ns}script"))
    assert len(scripts) == 2, "a map name ended or swallowed a script element"
    assert json.loads(scripts[0].text)["title"].startswith(search_map.name)
    names = [search_map.name, *search_map.obstacle_names]
    md = render_markdown([Heading(1, names[0], "top"), Para([*names, Code(names[0])]),
                          Table(["name"], [[n] for n in names] + [[Code(n)] for n in names])])
    rendered = MarkdownIt("commonmark").enable("table").render(md)
    tags = {el.tag.replace(ns, "") for el in html5lib.parse(rendered).iter()
            if isinstance(el.tag, str)}
    allowed = {"html", "head", "body", "h1", "p", "code", "table", "thead", "tbody", "tr",
               "th", "td"}
    assert tags <= allowed, f"markup from a name in Markdown: {sorted(tags - allowed)}"


def attempt(kind: str, payload: bytes, workdir: str | Path, *, seconds: float = 20.0,
            reader: Callable[[str, Path], None] | None = None) -> Attempt:
    """Write ``payload`` as a file of ``kind`` in ``workdir`` and read it as trisearch does."""
    path = Path(workdir) / f"fuzz{_SUFFIX[kind]}"
    path.write_bytes(payload)
    try:
        with time_limit(seconds):
            (reader or _read_one)(kind, path)
    except InputError as exc:
        return Attempt(kind, "refused", str(exc))
    except _Hang as exc:
        return Attempt(kind, "hang", str(exc))
    except Exception:  # noqa: BLE001 - any other exception breaks the rule
        return Attempt(kind, "crash", traceback.format_exc(limit=6))
    return Attempt(kind, "works", "")


def judge(result: Attempt, *, max_message: int = 2000) -> Verdict:
    """The rule: works, or refused with one bounded, printable line."""
    if result.outcome == "works":
        return Verdict(True, "")
    if result.outcome != "refused":
        return Verdict(False, f"{result.outcome}: {result.detail}")
    msg = result.detail
    if "\n" in msg or not msg.strip():
        return Verdict(False, f"refused, but not with one line: {msg[:300]!r}")
    if len(msg) > max_message:
        return Verdict(False, f"refused with a message of {len(msg)} characters")
    try:
        msg.encode("utf-8")
    except UnicodeEncodeError:
        return Verdict(False, f"refused with an unprintable message: {msg[:100]!r}")
    return Verdict(True, "")
