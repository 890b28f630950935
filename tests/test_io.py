"""The edge room :mod:`trisearch.io`: readers with limits, strict values, safe writers."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from trisearch.errors import InputError
from trisearch.io import (
    LEDGER,
    atomic_path,
    atomic_write,
    bounded,
    build_dir,
    check_coordinates,
    foreign_entries,
    install_tree,
    json_depth,
    loads_json,
    loads_toml,
    loads_yaml,
    number,
    prepare_out_dir,
    read_bytes,
    read_text,
)


def test_bounded_never_formats_a_huge_value() -> None:
    huge: list = ["lol"] * 10
    for _ in range(30):  # 10**30 leaves: formatting it whole would never return
        huge = [huge] * 10
    assert len(bounded(huge)) <= 80
    assert "digits" in bounded(10 ** 5000)
    assert bounded("\ud800").isascii()


def test_read_bytes_caps_the_size(tmp_path: Path) -> None:
    p = tmp_path / "big.json"
    p.write_bytes(b" " * 2000)
    assert len(read_bytes(p, limit=2000)) == 2000
    with pytest.raises(InputError, match="exceeds the limit of 1999 bytes"):
        read_bytes(p, limit=1999)


@pytest.mark.parametrize("kind", ["fifo", "dir", "device", "missing", "nul"])
def test_only_regular_files_are_read(kind: str, tmp_path: Path) -> None:
    p = tmp_path / "x"
    if kind == "fifo":
        os.mkfifo(p)
    elif kind == "dir":
        p.mkdir()
    elif kind == "device":
        p.symlink_to("/dev/zero")
    elif kind == "nul":
        p = tmp_path / "x\0y"
    with pytest.raises(InputError):
        read_text(p)


def test_json_limits() -> None:
    assert json_depth('{"a": "[[[[", "b": [[1]]}') == 3
    assert loads_json('{"x": [1, 2.5, -3]}', source="s") == {"x": [1, 2.5, -3]}
    with pytest.raises(InputError, match="nested 65 levels"):
        loads_json("[" * 65 + "]" * 65, source="s")
    with pytest.raises(InputError, match="digits"):
        loads_json("1" * 31, source="s")
    with pytest.raises(InputError, match="not finite"):
        loads_json("1e999", source="s")
    with pytest.raises(InputError, match="not valid JSON"):
        loads_json("{", source="s")


def test_yaml_refuses_aliases_and_depth_but_allows_anchors() -> None:
    assert loads_yaml("a: &x 1\nb: 2\n", source="y") == {"a": 1, "b": 2}
    with pytest.raises(InputError, match="aliases"):
        loads_yaml("a: &x 1\nb: *x\n", source="y")
    with pytest.raises(InputError, match="nested"):
        loads_yaml("- " * 100 + "x", source="y")
    with pytest.raises(InputError, match="characters"):
        loads_yaml("r: 1." + "5" * 100, source="y")


def test_toml_depth() -> None:
    assert loads_toml("[a.b]\nx = 1\n", source="t") == {"a": {"b": {"x": 1}}}
    with pytest.raises(InputError, match="nested"):
        loads_toml("[" + ".".join("t" * 70) + "]\n", source="t")


@pytest.mark.parametrize("value", [True, None, "1", float("nan"), float("inf"), 1e8, 10 ** 30])
def test_number_is_strict(value: object) -> None:
    with pytest.raises(InputError, match="'m'"):
        number(value, where="f", member="m")


def test_number_accepts_strings_only_when_asked() -> None:
    assert number("2.5", where="f", member="m", strings=True) == 2.5
    assert number(3, where="f", member="m", positive=True) == 3.0
    with pytest.raises(InputError, match="> 0"):
        number(0, where="f", member="m", positive=True)


def test_check_coordinates_counts_without_recursion() -> None:
    assert check_coordinates([[[0, 0], [1, 0], [1, 1.5, 2]]], where="w") == 3
    for bad in ([[0, False]], [[0, "1"]], [[0, 1, 2, 3]], 5, [[0, 1e8]]):
        with pytest.raises(InputError):
            check_coordinates(bad, where="w")
    deep: list = [[0, 0]]
    for _ in range(5000):
        deep = [deep]
    assert check_coordinates(deep, where="w") == 1


# -- writers ----------------------------------------------------------------------------------
def test_atomic_write_keeps_the_old_file_on_failure(tmp_path: Path) -> None:
    p = tmp_path / "a.txt"
    p.write_text("old")
    with pytest.raises(RuntimeError), atomic_path(p, flag="--x") as tmp:
        tmp.write_text("half")
        raise RuntimeError("interrupted")
    assert p.read_text() == "old"
    assert sorted(q.name for q in tmp_path.iterdir()) == ["a.txt"]
    atomic_write(p, "new", flag="--x")
    assert p.read_text() == "new"


def test_atomic_write_refuses_links(tmp_path: Path) -> None:
    victim = tmp_path / "v"
    victim.write_text("keep")
    link = tmp_path / "l"
    link.symlink_to(victim)
    with pytest.raises(InputError, match="symbolic link"):
        atomic_write(link, "x", flag="--x")
    assert victim.read_text() == "keep" and link.is_symlink()


def _build(tmp: Path, files: dict[str, str]) -> None:
    for rel, text in files.items():
        (tmp / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp / rel).write_text(text)


def test_install_tree_replaces_only_its_own_files(tmp_path: Path) -> None:
    out = tmp_path / "out"
    with build_dir(out) as tmp:
        _build(tmp, {"index.html": "1", "images/a.png": "a", "images/old.png": "o"})
        install_tree(tmp, out, flag="--out")
    assert foreign_entries(out) == []
    with build_dir(out) as tmp:  # a rerun: no --force needed, a file no longer made goes
        _build(tmp, {"index.html": "2", "images/a.png": "b"})
        install_tree(tmp, out, flag="--out")
    assert (out / "index.html").read_text() == "2" and not (out / "images/old.png").exists()
    (out / "thesis.tex").write_text("mine")
    (out / "images" / "a.png").write_text("edited by hand")
    assert foreign_entries(out) == ["images/a.png", "thesis.tex"]
    with pytest.raises(InputError, match="did not write"):
        prepare_out_dir(out, flag="--out")
    with build_dir(out) as tmp, pytest.raises(InputError, match="did not write"):
        _build(tmp, {"index.html": "3"})
        install_tree(tmp, out, flag="--out")
    assert (out / "index.html").read_text() == "2"
    with build_dir(out) as tmp, pytest.raises(InputError, match="even with --force"):
        _build(tmp, {"index.html": "4", "images/a.png": "c"})  # the edited one is foreign
        install_tree(tmp, out, flag="--out", force=True)
    assert (out / "images/a.png").read_text() == "edited by hand"
    assert (out / "index.html").read_text() == "2"
    with build_dir(out) as tmp:  # --force: ours replaced, the edited one and thesis kept
        _build(tmp, {"index.html": "4"})
        install_tree(tmp, out, flag="--out", force=True)
    assert (out / "thesis.tex").read_text() == "mine"
    assert (out / "index.html").read_text() == "4"
    assert (out / "images/a.png").read_text() == "edited by hand"
    assert (out / LEDGER).is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no temporary left


def test_install_tree_never_replaces_a_link_even_with_force(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    victim = tmp_path / "v"
    victim.write_text("keep")
    (out / "index.html").symlink_to(victim)
    with build_dir(out) as tmp, pytest.raises(InputError, match="not a regular file"):
        _build(tmp, {"index.html": "x"})
        install_tree(tmp, out, flag="--out", force=True)
    assert victim.read_text() == "keep" and (out / "index.html").is_symlink()


def test_a_forged_ledger_cannot_claim_other_files(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "thesis.tex").write_text("mine")
    (out / LEDGER).write_text('{"files": {"thesis.tex": "0000", "../x": "1"}}')
    assert foreign_entries(out) == ["thesis.tex"]
