"""spec/ stays true: every paper item listed, every dotted name imports, every test id exists."""

from __future__ import annotations

import ast
import importlib
import sys
from functools import cache
from pathlib import Path

import pytest

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "spec"

#: Every numbered item of the paper, typed from the paper independently of spec/.
PAPER_ITEMS = (
    [f"Ass. 2.{n}" for n in range(1, 9)]
    + [f"Def. 2.{n}" for n in range(1, 5)]
    + ["eq. (1)", "eq. (2)", "eq. (3)", "Theorem 3.1"]
    + [f"§3.1 step {n}" for n in range(1, 8)]
    + ["§3.2", "§3.3", "§3.4", "§4.1", "§4.2"]
)
FIELDS = {"id", "section", "statement", "interpretation", "implemented_by", "verified_by",
          "status"}


def load_items() -> list[dict]:
    items = []
    for path in sorted(SPEC.glob("*.toml")):
        with path.open("rb") as fh:
            for item in tomllib.load(fh).get("item", []):
                items.append({**item, "_file": path.name})
    return items


ITEMS = load_items()


def test_every_paper_item_is_listed_once() -> None:
    ids = [i["id"] for i in ITEMS]
    dupes = sorted({i for i in ids if ids.count(i) > 1})
    assert not dupes, f"listed more than once: {dupes}"
    missing = [i for i in PAPER_ITEMS if i not in ids]
    assert not missing, f"paper items missing from spec/: {missing}"


@pytest.mark.parametrize("item", ITEMS, ids=[i["id"] for i in ITEMS])
def test_item_is_well_formed(item: dict) -> None:
    missing = FIELDS - set(item)
    assert not missing, f"{item['_file']}: {item['id']} lacks {sorted(missing)}"
    assert item["statement"].strip()
    assert item["status"] in ("complete", "pending")
    if item["status"] == "pending":
        assert isinstance(item.get("pending_issue"), int), f"{item['id']}: pending needs an issue"
    else:
        assert item["implemented_by"], f"{item['id']}: complete but implemented by nothing"
        assert item["verified_by"], f"{item['id']}: complete but verified by nothing"


def _import_dotted(name: str) -> object:
    parts = name.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        for attr in parts[cut:]:
            obj = getattr(obj, attr)
        return obj
    raise ImportError(name)


@pytest.mark.parametrize("item", ITEMS, ids=[i["id"] for i in ITEMS])
def test_implemented_by_imports(item: dict) -> None:
    for name in item["implemented_by"]:
        try:
            _import_dotted(name)
        except (ImportError, AttributeError) as exc:
            pytest.fail(f"{item['id']}: implemented_by {name!r} does not import ({exc})")


@cache
def _defined_tests(path: Path) -> frozenset[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names: set[str] = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.ClassDef):
            for sub in node.body:
                if isinstance(sub, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    names.add(f"{node.name}::{sub.name}")
    return frozenset(names)


@pytest.mark.parametrize("item", ITEMS, ids=[i["id"] for i in ITEMS])
def test_verified_by_exists(item: dict) -> None:
    for node_id in item["verified_by"]:
        file_part, _, test_part = node_id.partition("::")
        path = ROOT / file_part
        assert path.is_file(), f"{item['id']}: no test file {file_part}"
        name = test_part.split("[", 1)[0]
        assert name.startswith("test") or "::test" in name, f"{node_id} is not a test"
        assert name in _defined_tests(path), f"{item['id']}: {node_id} is not defined"
