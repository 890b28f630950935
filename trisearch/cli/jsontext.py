"""``json.dumps(obj, indent=1, allow_nan=False)``, the same text, faster.

The standard library writes indented JSON in pure Python, a generator per container: on the
speckle map of issue 23 (5.8 MB of witnesses, places and coordinates) that is about 0.7 s of
``check --json``.  :func:`dumps` builds the same text from lists, with the standard library's
own string encoder and ``float.__repr__``; anything it does not know (a type ``json`` would
hand to ``default``, a key that is not a string, a NaN or an infinity) is left to ``json``
itself, which then writes or refuses it as it always did.  ``tests/test_jsontext.py``
compares the two texts.
"""

from __future__ import annotations

import json
import math
from json.encoder import encode_basestring_ascii
from typing import Any

__all__ = ["dumps"]


class _Unusual(Exception):
    """A value that :func:`dumps` leaves to ``json.dumps``."""


def dumps(obj: Any) -> str:
    """``json.dumps(obj, indent=1, allow_nan=False)``."""
    out: list[str] = []
    try:
        _value(obj, "\n", out)
    except _Unusual:
        return json.dumps(obj, indent=1, allow_nan=False)
    return "".join(out)


def _scalar(o: Any) -> str | None:
    """The text of a JSON scalar, in ``json``'s order of tests; None for a container."""
    if isinstance(o, str):
        return encode_basestring_ascii(o)
    if o is None:
        return "null"
    if o is True:
        return "true"
    if o is False:
        return "false"
    if isinstance(o, int):
        return int.__repr__(o)
    if isinstance(o, float):
        return _float(o)
    if isinstance(o, (list, tuple, dict)):
        return None
    raise _Unusual


def _float(o: float) -> str:
    if o != o or o in (math.inf, -math.inf):
        raise _Unusual  # json refuses it (allow_nan=False)
    return float.__repr__(o)


def _value(o: Any, nl: str, out: list[str]) -> None:
    """Append the text of ``o``; ``nl`` is a newline and the indent of ``o``'s line."""
    t = type(o)
    if t is float:
        out.append(_float(o))
    elif t is str:
        out.append(encode_basestring_ascii(o))
    elif t is dict:
        _dict(o, nl, out)
    elif t is list or t is tuple:
        _list(o, nl, out)
    else:
        text = _scalar(o)
        if text is not None:
            out.append(text)
        elif isinstance(o, dict):
            _dict(o, nl, out)
        else:
            _list(o, nl, out)


def _floats(o: list | tuple, nl: str) -> str | None:
    """The text of a list of floats (a point, a ring's coordinates), or None.  ``repr`` of a
    list of floats is ``float.__repr__`` of each, joined by ", " (which no float's text holds);
    "n" is only in the texts of NaN and the infinities."""
    for v in o:
        if type(v) is not float:
            return None
    text = repr(list(o) if type(o) is tuple else o)
    if "n" in text:
        raise _Unusual  # json refuses it (allow_nan=False)
    inner = nl + " "
    return "[" + inner + text[1:-1].replace(", ", "," + inner) + nl + "]"


def _list(o: list | tuple, nl: str, out: list[str]) -> None:
    if not o:
        out.append("[]")
        return
    text = _floats(o, nl)
    if text is not None:
        out.append(text)
        return
    inner = nl + " "
    out.append("[" + inner)
    sep = "," + inner
    first = True
    for v in o:
        if not first:
            out.append(sep)
        first = False
        t = type(v)
        if (t is list or t is tuple) and v and (text := _floats(v, inner)) is not None:
            out.append(text)  # a point of a line or ring
        else:
            _value(v, inner, out)
    out.append(nl + "]")


def _dict(o: dict, nl: str, out: list[str]) -> None:
    if not o:
        out.append("{}")
        return
    inner = nl + " "
    sep = "," + inner
    out.append("{" + inner)
    first = True
    for key, v in o.items():
        if type(key) is not str and not isinstance(key, str):
            raise _Unusual
        out.append((sep if not first else "") + encode_basestring_ascii(key) + ": ")
        first = False
        _value(v, inner, out)
    out.append(nl + "}")
