"""Branch coverage of the core, per module, against floors that only go up (issue 27).

    python tests/coverage_floor.py [--data .coverage] [--update]

Reads the coverage data the test run wrote (``pytest --cov=trisearch --cov-branch``; with
pytest-xdist the workers' data is combined into one file), prints branch coverage for every
module of the core (algorithm/, kernel/, verify/, assumptions/, markov/, maps/, io/) and each
package, and exits 1 when a module is below its floor in ``tests/coverage-floors.json``.
``--update`` raises each floor to today's figure (never lowers one) and adds new modules.

The kernel's compiled modules (those that import numba's ``njit``) are not measured: their
code runs as machine code, which coverage cannot see; they count through the reference they
equal (``properties/test_differential*.py``), whose modules have floors.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path

import coverage

ROOT = Path(__file__).resolve().parent.parent
FLOORS = ROOT / "tests" / "coverage-floors.json"
CORE = ("algorithm", "kernel", "verify", "assumptions", "markov", "maps", "io")


def _compiled(path: Path) -> bool:
    return "from numba import njit" in path.read_text()


def core_modules() -> list[str]:
    """The core's modules, as paths relative to the checkout (compiled kernel modules left
    out: module docstring)."""
    out = []
    for pkg in CORE:
        for p in sorted((ROOT / "trisearch" / pkg).rglob("*.py")):
            if not _compiled(p):
                out.append(p.relative_to(ROOT).as_posix())
    return out


def measure(data: Path) -> dict[str, tuple[int, int]]:
    """(covered branches, branches) of every core module, from the coverage data file."""
    # source: modules no test imported are reported too (0 %)
    cov = coverage.Coverage(data_file=str(data), source=[str(ROOT / "trisearch")], branch=True)
    cov.load()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "cov.json"
        cov.json_report(outfile=str(out), include=[str(ROOT / m) for m in core_modules()],
                        ignore_errors=True)
        files = json.loads(out.read_text())["files"]
    got: dict[str, tuple[int, int]] = {}
    for name, f in files.items():
        rel = Path(name).resolve().relative_to(ROOT).as_posix() if Path(name).is_absolute() \
            else Path(name).as_posix()
        s = f["summary"]
        got[rel] = (s.get("covered_branches", 0), s.get("num_branches", 0))
    return got


def pct(covered: int, total: int) -> float:
    return 100.0 * covered / total if total else 100.0


def report(got: dict[str, tuple[int, int]], floors: dict[str, float]) -> list[str]:
    """Print the table; return the modules below their floors."""
    below = []
    print(f"{'core module (branch coverage)':<46} {'branches':>13} {'cover':>7} {'floor':>6}")
    for pkg in CORE:
        mods = sorted(m for m in got if m.startswith(f"trisearch/{pkg}/"))
        for m in mods:
            c, t = got[m]
            floor = floors.get(m)
            mark = ""
            if floor is not None and pct(c, t) < floor:
                below.append(m)
                mark = "  BELOW FLOOR"
            shown = "-" if floor is None else f"{floor:.1f}"
            print(f"  {m[len('trisearch/'):]:<44} {c:>6}/{t:<6} {pct(c, t):>6.1f}% {shown:>6}"
                  f"{mark}")
        c = sum(got[m][0] for m in mods)
        t = sum(got[m][1] for m in mods)
        print(f"{pkg + '/ (all)':<46} {c:>6}/{t:<6} {pct(c, t):>6.1f}%")
    return below


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=ROOT / ".coverage")
    ap.add_argument("--update", action="store_true", help="raise the floors to today's figures")
    args = ap.parse_args(argv)
    if not args.data.is_file():
        print(f"coverage_floor: no coverage data {args.data} (run pytest with --cov)",
              file=sys.stderr)
        return 2
    floors = json.loads(FLOORS.read_text()) if FLOORS.is_file() else {}
    got = measure(args.data)
    if args.update:
        for m, (c, t) in got.items():
            now = math.floor(pct(c, t) * 10) / 10  # one decimal, rounded down
            floors[m] = max(floors.get(m, 0.0), now)
        FLOORS.write_text(json.dumps(dict(sorted(floors.items())), indent=1) + "\n")
    below = report(got, floors)
    if below:
        print(f"coverage_floor: {len(below)} module(s) below their branch-coverage floor "
              f"({FLOORS.name}): {', '.join(below)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
