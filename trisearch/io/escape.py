"""Text a user controls, escaped for the format it lands in (issue 23).

Map and feature names, properties, variant names, paths and trace headers reach Markdown
pages, HTML pages and JSON inside ``<script>`` elements.  Each place has its own rule:

* :func:`md_text` -- Markdown text: HTML-escaped (``&``, ``<``, ``>`` become character
  references, which CommonMark decodes back to the literal characters) and every ASCII
  punctuation character with a Markdown meaning there backslash-escaped, so no emphasis,
  link, heading, list, table cell or raw HTML can start inside it; line breaks become spaces
  and leading blanks character references (four would start an indented code block).
* :func:`md_code` -- a Markdown code span whose backtick fence is longer than any run of
  backticks inside it (code spans are literal: no escaping applies inside them); ``|`` is
  written ``\\|`` for a table cell.
* :func:`md_fence` -- a fenced code block that no line of the text can close.
* :func:`md_href` -- a link destination, percent-encoded.
* :func:`script_json` -- JSON safe inside ``<script>``: ``<``, ``>``, ``&``, U+2028 and U+2029
  as ``\\uXXXX`` escapes (so ``</script>`` or ``<!--<script>`` cannot end or stall the
  element), and a non-finite number refused (it is not JSON).
* :func:`finite_json` -- a copy of a JSON value with every non-finite float replaced by
  ``None``, and the paths where that happened.

>>> md_text("<b>*x*</b>")
'&lt;b&gt;\\\\*x\\\\*&lt;/b&gt;'
>>> md_code("a`b")
'``a`b``'
>>> script_json({"name": "</script>"})
'{"name":"\\\\u003c/script\\\\u003e"}'
"""

from __future__ import annotations

import html
import json
import math
import re
from pathlib import Path
from typing import Any
from urllib.parse import quote

__all__ = ["file_stem", "finite_json", "md_code", "md_fence", "md_href", "md_text", "safe_href",
           "script_json", "valid_text"]

#: The ASCII punctuation that starts or ends Markdown syntax anywhere in a line (emphasis, code,
#: links and images, GFM tables and strikethrough, headings' closing #s); ``&``, ``<`` and
#: ``>`` are written as character references instead.  ``(``, ``)``, ``!`` mean nothing
#: without an unescaped ``[``, and ``+``, ``-``, ``=`` and ``1.``/``1)`` only at a line's
#: start (lists, breaks): those are escaped there alone.
_MD_PUNCT = "\\`*_[]|~#"
_LINE_START = re.compile(r"[+\-=]|\d{1,9}[.)]")
_MD_ESCAPES = str.maketrans({c: "\\" + c for c in _MD_PUNCT})
_SURROGATES = re.compile("[\ud800-\udfff]")
_LINE_BREAKS = re.compile(r"[\r\n\u2028\u2029\x0b\x0c\x85]+")
_SCRIPT_ESCAPES = {"<": "\\u003c", ">": "\\u003e", "&": "\\u0026", "\u2028": "\\u2028",
                   "\u2029": "\\u2029"}


def _one_line(text: str) -> str:
    return _LINE_BREAKS.sub(" ", text)


def md_text(text: str) -> str:
    """``text`` as literal Markdown text (CommonMark and GFM tables), on one line."""
    body = _one_line(str(text)).translate(_MD_ESCAPES)
    stripped = body.lstrip(" \t")
    start = _LINE_START.match(stripped)
    if start:  # a list marker or a break at the line's start: escape its punctuation
        at = len(body) - len(stripped) + start.end() - 1
        body = body[:at] + "\\" + body[at:]
    body = html.escape(body, quote=False)
    lead = len(body) - len(body.lstrip(" \t"))  # indentation would start a code block
    return "".join(f"&#{ord(c)};" for c in body[:lead]) + body[lead:]


def md_code(text: str, *, table: bool = True) -> str:
    """``text`` as one literal Markdown code span (``table``: safe in a GFM table cell)."""
    body = _one_line(str(text))
    if table:
        body = body.replace("|", "\\|")
    runs = [len(m) for m in re.findall(r"`+", body)]
    fence = "`" * (max(runs, default=0) + 1)
    if body.startswith(("`", " ")) or body.endswith(("`", " ")) or not body:
        body = f" {body} "
    return f"{fence}{body}{fence}"


def md_fence(text: str) -> str:
    """``text`` as a fenced code block that none of its lines can close."""
    runs = [len(m) for m in re.findall(r"`{3,}", text)]
    fence = "`" * max(3, max(runs, default=0) + 1)
    return f"{fence}\n{text}\n{fence}"


def safe_href(href: str) -> str:
    """A relative link target that no browser reads as a scheme (``javascript:``...)."""
    first = href.split("/", 1)[0]
    return f"./{href}" if ":" in first else href


def md_href(href: str) -> str:
    """A link destination for Markdown: percent-encoded, never a scheme it did not have."""
    return quote(safe_href(href), safe="/._-~#")


def finite_json(value: Any, path: str = "$", bad: list[str] | None = None
                ) -> tuple[Any, list[str]]:
    """``value`` with every NaN or infinity replaced by ``None``; and the JSON paths of those
    (so a caller can say so)."""
    bad = [] if bad is None else bad
    if isinstance(value, float) and not math.isfinite(value):
        bad.append(path)
        return None, bad
    if isinstance(value, dict):
        return {k: finite_json(v, f"{path}.{k}", bad)[0] for k, v in value.items()}, bad
    if isinstance(value, (list, tuple)):
        return [finite_json(v, f"{path}[{i}]", bad)[0] for i, v in enumerate(value)], bad
    return value, bad


def script_json(value: Any) -> str:
    """Compact JSON for a ``<script>`` element; raises ``ValueError`` on a non-finite number."""
    text = json.dumps(value, separators=(",", ":"), allow_nan=False)
    return re.sub("[<>&\u2028\u2029]", lambda m: _SCRIPT_ESCAPES[m.group()], text)


def valid_text(text: str) -> str:
    """``text`` with every lone surrogate (an undecodable byte of a file name, or a ``\\ud800``
    escape) replaced by U+FFFD, so that any output can encode it."""
    return _SURROGATES.sub("\ufffd", text)


def file_stem(path: str | Path, limit: int = 200) -> str:
    """A file's stem as a map name: valid Unicode, at most ``limit`` characters."""
    return valid_text(Path(path).stem[:limit])
