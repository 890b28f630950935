"""Issue 23: the ROS YAML is parsed once, with libyaml where available, and its
``trisearch:`` block has caps like GeoJSON's."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from trisearch.errors import InputError, MapError
from trisearch.io import formats
from trisearch.io.formats import loads_yaml
from trisearch.maps import rosmap
from trisearch.maps.rosmap import BLOCK_LIMITS, load_rosmap

HEAD = ("image: m.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")


def _map(tmp: Path, tail: str = "") -> Path:
    img = np.full((30, 40), 254, dtype=np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = 0
    Image.fromarray(img).save(tmp / "m.pgm")
    path = tmp / "m.yaml"
    path.write_text(HEAD + tail)
    return path


def test_libyaml_is_used_when_pyyaml_has_it() -> None:
    assert formats._C == bool(getattr(yaml, "__with_libyaml__", False))
    if formats._C:
        assert issubclass(formats._CLoader, yaml.CSafeLoader)


@pytest.mark.parametrize("text", ["a: &x 1\nb: *x\n", "- " * 100 + "x", "[" * 70 + "]" * 70,
                                  "r: 1." + "5" * 100, "i: " + "9" * 40])
def test_the_limits_hold_on_both_loaders(text: str, monkeypatch: pytest.MonkeyPatch) -> None:
    with pytest.raises(InputError):
        loads_yaml(text, source="y")
    monkeypatch.setattr(formats, "_C", False)
    with pytest.raises(InputError):
        loads_yaml(text, source="y")


def test_both_loaders_read_the_same(monkeypatch: pytest.MonkeyPatch) -> None:
    text = (HEAD + "mode: Trinary\nlist: [1, 2.5, -3, 0x1f, 1e3, .inf, yes, ~, 'q']\n"
            "anchored: &a {k: v}\nnested: [[1, [2, [3]]]]\nbinary: !!binary aGk=\n"
            "last: {a: [1, {b: 2}]}\n")
    fast = loads_yaml(text, source="y")
    some = loads_yaml(text, source="y", keys=["mode", "nested", "last", "absent"])
    monkeypatch.setattr(formats, "_C", False)
    slow = loads_yaml(text, source="y")
    assert slow == fast
    assert some == {k: slow[k] for k in ("mode", "nested", "last")}


@pytest.mark.parametrize("text", ["- 1\n- [2]\n", "just text", "", "a: 1\n---\nb: 2\n",
                                  "a: [1\n"])
def test_keys_change_nothing_but_the_members_built(text: str) -> None:
    def outcome(**kw: object) -> object:
        try:
            return loads_yaml(text, source="y", **kw)  # type: ignore[arg-type]
        except InputError as exc:
            return str(exc)
    assert outcome() == outcome(keys=["a"]) or isinstance(outcome(), dict)


def test_the_yaml_is_parsed_once(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = _map(tmp_path, "trisearch:\n  starts: [[1.0, 1.0]]\n  targets: [[3.0, 2.0]]\n")
    calls = []
    real = formats._load
    monkeypatch.setattr(formats, "_load",
                        lambda text, keys=None: calls.append(keys) or real(text, keys))
    monkeypatch.setattr(yaml, "safe_load", lambda *a, **k: pytest.fail("parsed again"))
    m = load_rosmap(path)
    assert m.starts == ((1.0, 1.0),) and m.targets == ((3.0, 2.0),) and len(calls) == 1
    assert calls[0] is not None and "trisearch" in calls[0]  # only the keys read are built


def test_a_large_ignored_key_loads_quickly(tmp_path: Path) -> None:
    path = _map(tmp_path, "ignored: [" + ", ".join(str(i) for i in range(70_000)) + "]\n")
    assert path.stat().st_size > 450_000
    t0 = time.process_time()
    load_rosmap(path)
    # pure-Python PyYAML took about 5 s (twice, with the block's own parse); libyaml < 1 s
    limit = 3.0 if formats._C else 30.0
    assert time.process_time() - t0 < limit


@pytest.mark.parametrize(("key", "n"), [("starts", BLOCK_LIMITS["starts"] + 1),
                                        ("targets", BLOCK_LIMITS["targets"] + 1)])
def test_the_block_has_caps(key: str, n: int, tmp_path: Path,
                            monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(BLOCK_LIMITS, key, 5)
    path = _map(tmp_path, f"trisearch:\n  {key}: [" + ", ".join(["[1.0, 1.0]"] * 6) + "]\n")
    with pytest.raises(MapError, match=f"trisearch.{key}' lists 6 points, more than the "
                                       f"limit of 5"):
        load_rosmap(path)
    assert n > 5 and BLOCK_LIMITS is rosmap.BLOCK_LIMITS


@pytest.mark.parametrize(("block", "message"), [
    ("trisearch: [1, 2]", "must be a mapping"),
    ("trisearch: {starts: 5}", "trisearch.starts' must be a list"),
    ("trisearch: {starts: [[1, [2, 3]]]}", r"trisearch.starts\[0\]' must be \[x, y\]"),
    ("trisearch: {targets: [[1.0, .nan]]}", "NaN or infinite"),
    ("trisearch: {targets: [[1.0, 1.0e+300]]}", "beyond"),
    ("trisearch: {targets: [[true, 1.0]]}", "2 or 3 numbers"),
    ("trisearch: {goals: []}", "unknown key 'trisearch.goals'"),
])
def test_bad_blocks_are_one_line(block: str, message: str, tmp_path: Path) -> None:
    with pytest.raises(MapError, match=message) as info:
        load_rosmap(_map(tmp_path, block + "\n"))
    assert "\n" not in str(info.value) and "m.yaml" in str(info.value)


# -- found by `python benchmarks/fuzz.py --seed 2323` (50 000 inputs, issue 23) --------------
@pytest.mark.parametrize("value", ["1.0e-320", "1e-7", "5.0e-324"])
def test_a_vanishing_resolution_is_one_line(value: str, tmp_path: Path) -> None:
    path = _map(tmp_path, "trisearch:\n  starts: [[1.0, 1.0]]\n")
    path.write_text(path.read_text().replace("resolution: 0.1", f"resolution: {value}"))
    with pytest.raises(MapError, match="'resolution' must be a positive number"):
        load_rosmap(path)


def test_a_nested_geojson_grid_origin_is_one_line() -> None:
    import json

    from trisearch.maps.geojson import loads_geojson

    doc = {"type": "FeatureCollection",
           "trisearch": {"grid": {"origin": [[0, 0], [0, 0]]}},
           "features": [{"type": "Feature", "properties": {"role": "area"},
                         "geometry": {"type": "Polygon", "coordinates": [
                             [[0, 0], [8, 0], [8, 6], [0, 6], [0, 0]]]}}]}
    with pytest.raises(MapError, match=r"trisearch.grid.origin must be \[x, y\]"):
        loads_geojson(json.dumps(doc), source="m.geojson")
