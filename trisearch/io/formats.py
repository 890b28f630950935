"""Parsing at the edge: JSON, YAML and TOML with depth, number and alias limits.

Each parser raises ``error`` (an :class:`~trisearch.errors.InputError`) with one line naming
the source and what is wrong; none can recurse without bound, expand YAML aliases or build
a number of unbounded size.

>>> loads_json('{"a": [1, 2.5]}', source="x.json")
{'a': [1, 2.5]}
>>> loads_json("[" * 100 + "]" * 100, source="x.json")
Traceback (most recent call last):
...
trisearch.errors.InputError: x.json: nested 100 levels deep, the limit is 64
"""

from __future__ import annotations

import json
import math
import re
import sys
from collections.abc import Iterable
from typing import Any

import numpy as np
import yaml
from yaml.composer import Composer
from yaml.constructor import SafeConstructor
from yaml.resolver import Resolver

from trisearch.errors import InputError
from trisearch.io.limits import MAX_DEPTH, MAX_INT_DIGITS, MAX_NUMBER_CHARS, bounded

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["json_depth", "loads_json", "loads_toml", "loads_yaml"]

_JSON_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)


def json_depth(text: str) -> int:
    """The deepest nesting of ``[``/``{`` outside strings (linear time, no recursion)."""
    stripped = _JSON_STRING.sub("", text)
    raw = np.frombuffer(stripped.encode("utf-8", "surrogatepass"), dtype=np.uint8)
    step = (np.isin(raw, (0x5B, 0x7B)).astype(np.int64)
            - np.isin(raw, (0x5D, 0x7D)).astype(np.int64))
    return int(np.cumsum(step).max()) if step.size else 0


def _number_hooks(source: str, error: type[InputError]) -> dict[str, Any]:
    def parse_int(s: str) -> int:
        if len(s.lstrip("-")) > MAX_INT_DIGITS:
            raise error(f"{source}: integer of {len(s)} digits; at most {MAX_INT_DIGITS} "
                        f"are accepted")
        return int(s)

    def parse_float(s: str) -> float:
        if len(s) > MAX_NUMBER_CHARS:
            raise error(f"{source}: number literal of {len(s)} characters; at most "
                        f"{MAX_NUMBER_CHARS} are accepted")
        value = float(s)
        if not math.isfinite(value):
            raise error(f"{source}: number {bounded(s)} is not finite (too large for a float)")
        return value

    def parse_constant(s: str) -> float:
        return float("nan")  # NaN, Infinity: refused by the member checks, which name them

    return {"parse_int": parse_int, "parse_float": parse_float,
            "parse_constant": parse_constant}


def loads_json(text: str, *, source: str, error: type[InputError] = InputError,
               max_depth: int = MAX_DEPTH) -> Any:
    """Parse JSON text with a nesting limit and bounded numbers."""
    depth = json_depth(text)
    if depth > max_depth:
        raise error(f"{source}: nested {depth} levels deep, the limit is {max_depth}")
    try:
        return json.loads(text, **_number_hooks(source, error))
    except json.JSONDecodeError as exc:
        raise error(f"{source}: not valid JSON (line {exc.lineno}, column {exc.colno}: "
                    f"{exc.msg})") from None
    except RecursionError:  # pragma: no cover - the depth check comes first
        raise error(f"{source}: nested too deeply") from None


class _Refused(Exception):
    """A YAML construct that :func:`loads_yaml` does not accept (with its reason)."""


class _Limits:
    """Composition without aliases and with a nesting limit (mixed into both loaders)."""

    max_depth = MAX_DEPTH
    _depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:  # noqa: D102
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise _Refused(f"aliases (*{str(event.anchor)[:30]}) are not accepted, at line "
                           f"{event.start_mark.line + 1}")
        self._depth += 1
        if self._depth > self.max_depth:
            raise _Refused(f"nested more than {self.max_depth} levels deep")
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _yaml_int(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> Any:
    digits = node.value.replace("_", "").lstrip("+-")
    if len(digits) > MAX_INT_DIGITS:
        raise _Refused(f"integer of {len(digits)} digits at line {node.start_mark.line + 1}; "
                       f"at most {MAX_INT_DIGITS} are accepted")
    return yaml.SafeLoader.construct_yaml_int(loader, node)


def _yaml_float(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> Any:
    if len(node.value) > MAX_NUMBER_CHARS:
        raise _Refused(f"number of {len(node.value)} characters at line "
                       f"{node.start_mark.line + 1}; at most {MAX_NUMBER_CHARS} are accepted")
    return yaml.SafeLoader.construct_yaml_float(loader, node)


class _PureLoader(_Limits, yaml.SafeLoader):
    """PyYAML's safe loader (pure Python) without aliases and with a nesting limit."""


_C = bool(getattr(yaml, "__with_libyaml__", False))
# (the composer and constructors of PyYAML, over events from libyaml or a list)
_OPEN = (yaml.SequenceStartEvent, yaml.MappingStartEvent)
_CLOSE = (yaml.SequenceEndEvent, yaml.MappingEndEvent)


class _CLoader(yaml.CSafeLoader if _C else yaml.SafeLoader):  # type: ignore[misc]
    """libyaml's safe loader (C scanner, parser and composer); only ever given a text that
    :func:`_check_events` has passed, so its recursive composer never meets deep nesting."""


def _events(text: str, keys: frozenset[str] | None = None) -> tuple[list[Any], int]:
    """libyaml's events of ``text``, checked against the limits of :class:`_Limits` (no
    recursion, no document built): no alias, at most :data:`MAX_DEPTH` levels (a scalar
    counts one).  With ``keys``, the members of a top-level mapping whose key is not among
    them are dropped (their events are still checked).  Returns the events kept (none
    without ``keys``) and how many were read."""
    depth, kept, total = 0, [], 0
    in_root = expect_key = skip = False  # inside a top-level mapping; its member's state
    for event in yaml.parse(text, Loader=yaml.CSafeLoader):
        total += 1
        kind = type(event)
        if kind is yaml.AliasEvent:
            raise _Refused(f"aliases (*{str(event.anchor)[:30]}) are not accepted, at line "
                           f"{event.start_mark.line + 1}")
        opens, closes = kind in _OPEN, kind in _CLOSE
        if depth + (opens or kind is yaml.ScalarEvent) > MAX_DEPTH:
            raise _Refused(f"nested more than {MAX_DEPTH} levels deep")
        if keys is not None:
            if in_root and depth == 1 and kind is yaml.MappingEndEvent:
                in_root, skip = False, False
            elif in_root and depth == 1:  # a key or a value of the top-level mapping starts
                if expect_key:
                    skip = not (kind is yaml.ScalarEvent and event.value in keys)
                expect_key = not expect_key
            elif depth == 0 and kind is yaml.MappingStartEvent:
                in_root, expect_key, skip = True, True, False
                kept.append(event)
                depth += 1
                continue
            if not skip:
                kept.append(event)
        depth += opens - closes
    return kept, total


class _EventLoader(_Limits, Composer, SafeConstructor, Resolver):
    """Compose and construct a document from a list of events (those :func:`_events` kept)."""

    def __init__(self, events: list[Any]) -> None:
        self._queue, self._at = events, 0
        Composer.__init__(self)
        SafeConstructor.__init__(self)
        Resolver.__init__(self)

    def check_event(self, *choices: type) -> bool:  # noqa: D102
        if self._at >= len(self._queue):
            return False
        return not choices or isinstance(self._queue[self._at], choices)

    def peek_event(self) -> Any:  # noqa: D102
        return self._queue[self._at] if self._at < len(self._queue) else None

    def get_event(self) -> Any:  # noqa: D102
        self._at += 1
        return self._queue[self._at - 1]

    def dispose(self) -> None:  # noqa: D102
        self._queue = []


for _loader in (_PureLoader, _CLoader, _EventLoader):
    _loader.add_constructor("tag:yaml.org,2002:int", _yaml_int)
    _loader.add_constructor("tag:yaml.org,2002:float", _yaml_float)


def _load(text: str, keys: frozenset[str] | None = None) -> Any:
    """One YAML document: with libyaml (its events checked first, then loaded in C, or with
    ``keys`` composed from the kept events: one parse), about ten times faster than pure
    Python; else PyYAML's pure-Python loader with the limits."""
    if not _C:  # pragma: no cover - PyYAML built without libyaml
        loader: Any = _PureLoader(text)
    else:
        kept, total = _events(text, keys)
        # the kept events composed in Python, or (when they are most of the document, or
        # all of it is wanted) the whole text in C, which is faster per event
        loader = _EventLoader(kept) if keys is not None and 2 * len(kept) < total \
            else _CLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def loads_yaml(text: str, *, source: str, error: type[InputError] = InputError,
               keys: Iterable[str] | None = None) -> Any:
    """Parse one YAML document safely: no aliases, bounded depth and numbers.

    ``keys``: when the document is a mapping, build only its members with these keys (the
    others are parsed and checked, never built: a map_server YAML's ignored keys cost
    little)."""
    try:
        return _load(text, None if keys is None else frozenset(keys))
    except _Refused as exc:
        raise error(f"{source}: YAML {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        if "nesting depth" in str(problem):  # libyaml's own limit (1000) met first
            raise error(f"{source}: YAML nested more than {MAX_DEPTH} levels deep") from None
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise error(f"{source}: not valid YAML ({bounded(problem, 80)}{at})") from None
    except (RecursionError, ValueError, OverflowError) as exc:
        raise error(f"{source}: unusable YAML ({type(exc).__name__})") from None


def _toml_depth(obj: Any) -> int:
    """Nesting depth of a parsed TOML document, without recursion."""
    deepest, stack = 0, [(obj, 1)]
    while stack:
        item, d = stack.pop()
        deepest = max(deepest, d)
        if isinstance(item, dict):
            stack.extend((v, d + 1) for v in item.values())
        elif isinstance(item, list):
            stack.extend((v, d + 1) for v in item)
    return deepest


def loads_toml(text: str, *, source: str, error: type[InputError] = InputError,
               max_depth: int = MAX_DEPTH) -> dict[str, Any]:
    """Parse TOML text; refuse nesting deeper than ``max_depth`` and huge integers."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{source}: not valid TOML ({bounded(str(exc), 100)})") from None
    except (RecursionError, ValueError) as exc:
        raise error(f"{source}: unusable TOML ({type(exc).__name__})") from None
    depth = _toml_depth(data)
    if depth > max_depth:
        raise error(f"{source}: tables nested {depth} levels deep, the limit is {max_depth}")
    return data
