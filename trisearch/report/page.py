"""One document model, two renderings: a self-contained HTML page and its Markdown twin.

The report is built as a list of blocks (:class:`Heading`, :class:`Para`, :class:`Figure`,
:class:`Table`, :class:`Warning`, :class:`CodeBlock`, :class:`Player`) whose text is made of
inlines (``str``, :class:`Code`, :class:`Link`, :class:`Status`, or lists of them).
:func:`render_html` embeds every picture as a ``data:`` URI, the style sheet inline and each
run player as an iframe's ``srcdoc`` (the page's own markup has no script; the players' scripts
run inside their frames; no external resource); :func:`render_markdown` refers to the pictures
and players as files beside the page.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Union

from trisearch.io.escape import md_code, md_fence, md_href, md_text, safe_href, valid_text

__all__ = ["Code", "CodeBlock", "Figure", "Heading", "Link", "Nav", "Para", "Status", "Table",
           "Player", "Warning", "render_html", "render_markdown"]


@dataclass(frozen=True)
class Code:
    text: str


@dataclass(frozen=True)
class Link:
    text: str
    href: str


@dataclass(frozen=True)
class Status:
    """A verdict word, coloured: ``ok`` True green, False red, None grey."""

    text: str
    ok: bool | None


Inline = Union[str, Code, Link, Status, list]  # noqa: UP007 - a runtime alias


@dataclass(frozen=True)
class Heading:
    level: int
    text: str
    id: str


@dataclass(frozen=True)
class Para:
    content: Inline


@dataclass(frozen=True)
class Warning:  # noqa: A001 - the block's name on the page
    content: Inline


@dataclass(frozen=True)
class Nav:
    """Links to the sections of the HTML page (left out of the Markdown twin)."""

    links: Sequence[tuple[str, str]]  # (text, id)


@dataclass(frozen=True)
class CodeBlock:
    text: str


@dataclass(frozen=True)
class Figure:
    """A picture (a PNG file under the build directory) with its caption and command."""

    file: str  # relative to the page, e.g. "images/map.png"
    alt: str
    caption: Inline
    commands: Sequence[str] = ()


@dataclass(frozen=True)
class Table:
    headers: Sequence[str]
    rows: Sequence[Sequence[Inline]]
    caption: Inline = ""
    numeric: Sequence[int] = field(default=())  # right-aligned columns


@dataclass(frozen=True)
class Player:
    """A run's HTML player (a file under the build directory), embedded in an iframe's
    ``srcdoc`` (so the page stays one file) and linked as a file in the Markdown twin."""

    file: str  # relative to the page, e.g. "players/s3-3.html"
    title: str
    caption: Inline
    height: int = 700
    commands: Sequence[str] = ()


Block = Union[Heading, Nav, Para, Warning, CodeBlock, Figure, Table, Player]  # noqa: UP007

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;color:#222;
background:#fff;line-height:1.45}
main{max-width:1180px;margin:0 auto;padding:1rem 1.5rem 3rem}
h1{font-size:1.7rem;margin:.6rem 0}h2{border-bottom:2px solid #ddd;padding-bottom:.2rem;
margin-top:2.2rem}h3{margin-top:1.6rem}
nav{background:#f4f4f4;padding:.4rem .8rem;border-radius:4px;font-size:.92rem}
nav a{margin-right:1rem}
.warning{background:#fdecea;border-left:6px solid #d62728;padding:.6rem .9rem;margin:1rem 0;
font-weight:500}
figure{margin:1rem 0 1.6rem}figure img{max-width:100%;height:auto;border:1px solid #ddd}
iframe.player{width:100%;max-width:800px;border:1px solid #ddd;display:block}
figcaption{font-size:.9rem;color:#444;margin-top:.3rem}
pre,code{font-family:ui-monospace,"DejaVu Sans Mono",Menlo,Consolas,monospace;font-size:.85em}
pre{background:#f6f8fa;padding:.5rem .7rem;overflow-x:auto;white-space:pre-wrap;
word-break:break-all;border-radius:4px}
figcaption pre{margin:.3rem 0}
table{border-collapse:collapse;margin:.6rem 0 1.2rem;font-size:.88rem;width:100%}
th,td{border:1px solid #ccc;padding:.25rem .45rem;vertical-align:top;text-align:left;
overflow-wrap:break-word}td code{overflow-wrap:anywhere}
th{background:#f0f0f0}td.num{text-align:right;font-variant-numeric:tabular-nums}
caption{caption-side:top;text-align:left;font-size:.9rem;color:#444;padding:.2rem 0}
.ok{color:#1a7f37;font-weight:600}.bad{color:#c62828;font-weight:700}.na{color:#777}
"""


def _inline_html(x: Inline) -> str:
    if isinstance(x, str):
        return html.escape(x)
    if isinstance(x, Code):
        return f"<code>{html.escape(x.text)}</code>"
    if isinstance(x, Link):
        return (f'<a href="{html.escape(safe_href(x.href), quote=True)}">'
                f"{html.escape(x.text)}</a>")
    if isinstance(x, Status):
        cls = "ok" if x.ok is True else "bad" if x.ok is False else "na"
        return f'<span class="{cls}">{html.escape(x.text)}</span>'
    if isinstance(x, list):
        return "".join(_inline_html(y) for y in x)
    return html.escape(str(x))


def _md_escape(text: str) -> str:
    """Markdown text, literal (:func:`trisearch.io.escape.md_text`)."""
    return md_text(text)


def _inline_md(x: Inline) -> str:
    if isinstance(x, str):
        return _md_escape(x)
    if isinstance(x, Code):
        return md_code(x.text)
    if isinstance(x, Link):
        return f"[{_md_escape(x.text)}]({md_href(x.href)})"
    if isinstance(x, Status):
        return f"**{_md_escape(x.text)}**" if x.ok is not None else _md_escape(x.text)
    if isinstance(x, list):
        return "".join(_inline_md(y) for y in x)
    return _md_escape(str(x))


def _player_html(b: Player, root: Path) -> str:
    doc = html.escape((root / b.file).read_text(encoding="utf-8"), quote=True)
    cmds = "".join(f"<pre>{html.escape(c)}</pre>" for c in b.commands)
    return (f'<figure><iframe class="player" title="{html.escape(b.title, quote=True)}" '
            f'style="height:{int(b.height)}px" srcdoc="{doc}"></iframe>'
            f"<figcaption>{_inline_html(b.caption)}"
            f"{'<br>produced by:' + cmds if cmds else ''}</figcaption></figure>")


def render_html(blocks: Sequence[Block], *, title: str, root: Path) -> str:
    """The HTML page; pictures are read from ``root / figure.file`` and embedded."""
    body: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            body.append(f'<h{b.level} id="{html.escape(b.id, quote=True)}">'
                        f"{html.escape(b.text)}</h{b.level}>")
        elif isinstance(b, Nav):
            body.append("<nav>" + "".join(f'<a href="#{i}">{html.escape(t)}</a>'
                                          for t, i in b.links) + "</nav>")
        elif isinstance(b, Para):
            body.append(f"<p>{_inline_html(b.content)}</p>")
        elif isinstance(b, Warning):
            body.append(f'<div class="warning" role="alert">{_inline_html(b.content)}</div>')
        elif isinstance(b, CodeBlock):
            body.append(f"<pre>{html.escape(b.text)}</pre>")
        elif isinstance(b, Figure):
            data = base64.b64encode((root / b.file).read_bytes()).decode("ascii")
            cmds = "".join(f"<pre>{html.escape(c)}</pre>" for c in b.commands)
            body.append(f'<figure><img src="data:image/png;base64,{data}" '
                        f'alt="{html.escape(b.alt, quote=True)}">'
                        f"<figcaption>{_inline_html(b.caption)}"
                        f"{'<br>produced by:' + cmds if cmds else ''}</figcaption></figure>")
        elif isinstance(b, Player):
            body.append(_player_html(b, root))
        elif isinstance(b, Table):
            head = "".join(f"<th>{html.escape(h)}</th>" for h in b.headers)
            rows = []
            for r in b.rows:
                cells = "".join(
                    f'<td class="num">{_inline_html(c)}</td>' if k in b.numeric
                    else f"<td>{_inline_html(c)}</td>" for k, c in enumerate(r))
                rows.append(f"<tr>{cells}</tr>")
            cap = f"<caption>{_inline_html(b.caption)}</caption>" if b.caption else ""
            body.append(f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>"
                        f"{''.join(rows)}</tbody></table>")
    return valid_text("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            "<meta name=\"generator\" content=\"trisearch report\">\n"
            f"<title>{html.escape(title)}</title>\n<style>{_CSS}</style>\n</head>\n<body>\n"
            "<main>\n" + "\n".join(body) + "\n</main>\n</body>\n</html>\n")
    # (valid_text: an undecodable byte of a file name shown anywhere becomes U+FFFD)


def render_markdown(blocks: Sequence[Block]) -> str:
    """The Markdown twin; pictures are linked as files (``figure.file``)."""
    out: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            out.append(f"{'#' * b.level} {_md_escape(b.text)}\n")
        elif isinstance(b, Para):
            out.append(_inline_md(b.content) + "\n")
        elif isinstance(b, Warning):
            out.append("> **Warning.** " + _inline_md(b.content) + "\n")
        elif isinstance(b, CodeBlock):
            out.append(md_fence(b.text) + "\n")
        elif isinstance(b, Figure):
            out.append(f"![{_md_escape(b.alt)}]({md_href(b.file)})\n")
            out.append("*" + _inline_md(b.caption).strip() + "*\n" if b.caption else "")
            if b.commands:
                out.append("Produced by:\n\n" + md_fence("\n".join(b.commands)) + "\n")
        elif isinstance(b, Player):
            out.append(f"[{_md_escape(b.title)}]({md_href(b.file)}) (an HTML player; open it in a "
                       f"browser)\n")
            out.append("*" + _inline_md(b.caption).strip() + "*\n" if b.caption else "")
            if b.commands:
                out.append("Produced by:\n\n" + md_fence("\n".join(b.commands)) + "\n")
        elif isinstance(b, Table):
            if b.caption:
                out.append(_inline_md(b.caption) + "\n")
            out.append("| " + " | ".join(_md_escape(h) for h in b.headers) + " |")
            out.append("| " + " | ".join("---:" if k in b.numeric else "---"
                                         for k in range(len(b.headers))) + " |")
            for r in b.rows:
                out.append("| " + " | ".join(_inline_md(c).replace("\n", " ") or " "
                                             for c in r) + " |")
            out.append("")
    return valid_text("\n".join(out).rstrip() + "\n")
