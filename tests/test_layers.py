"""The arrows between the rooms point down (ARCHITECTURE.md): checked on every import."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "trisearch"

#: room -> rooms it must never import (its imports, even inside functions).
FORBIDDEN = {
    "grid": ("cli", "plotting", "report", "sweep", "smc"),
    "params": ("cli", "plotting", "report", "sweep", "smc"),
    "maps": ("cli", "plotting", "report", "sweep", "smc"),
    "accessibility": ("cli", "plotting", "report", "sweep", "smc"),
    "assumptions": ("cli", "plotting", "report", "sweep", "smc"),
    "algorithm": ("cli", "plotting", "report", "sweep", "smc"),
    "sweep": ("cli", "plotting", "report", "smc"),
    # smc/ sits beside sweep/ (its store and executors); nothing in the core imports it
    "smc": ("cli", "plotting", "report", "verify"),
    "plotting": ("cli", "report"),
    "report": ("cli",),
    # the edge every reader and writer goes through sits just above grid.py (issue 23: the
    # hostile-input harness that imported the engines moved up, to trisearch/_hostile.py)
    "io": ("cli", "plotting", "report", "verify", "sweep", "kernel", "baselines", "markov",
           "algorithm", "assumptions", "accessibility", "maps", "params", "strategies",
           "_strategies", "_hostile", "draws"),
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
    return out


def _room_files(room: str) -> list[Path]:
    single = PACKAGE / f"{room}.py"
    return [single] if single.is_file() else sorted((PACKAGE / room).rglob("*.py"))


@pytest.mark.parametrize("room", sorted(FORBIDDEN))
def test_room_imports_only_downwards(room: str) -> None:
    files = _room_files(room)
    assert files, f"no module for room {room}"
    bad = [f"{f.relative_to(PACKAGE)} imports {m}" for f in files for m in _imports(f)
           if any(m == f"trisearch.{up}" or m.startswith(f"trisearch.{up}.")
                  for up in FORBIDDEN[room])]
    assert not bad, bad


def test_nothing_in_the_package_imports_the_hostile_input_harness() -> None:
    """trisearch/_hostile.py sits above every room (it drives the engines, readers and
    writers); only tests and benchmarks may import it."""
    bad = [str(f.relative_to(PACKAGE)) for f in sorted(PACKAGE.rglob("*.py"))
           if f.name != "_hostile.py" and any(m == "trisearch._hostile" for m in _imports(f))]
    assert not bad, bad
