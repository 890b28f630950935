"""Mutation testing of the core: how many deliberately broken programs does the suite catch?

    python benchmarks/mutation.py [--sample N] [--seed S] [--modules GLOB ...] [--timeout T]
                                  [--json FILE] [--list] [--rerun FILE [--fixed]]

Our own AST mutator (no extra dependency).  For each module it finds every *mutation point*
(one small change each): a comparison operator swapped (``<``/``<=``, ``>``/``>=``,
``==``/``!=``, ``in``/``not in``, ``is``/``is not``), an arithmetic operator swapped
(``+``/``-``, ``*``/``/``, ``//``/``*``, ``%``/``*``), ``and``/``or`` swapped, a ``not``
dropped, an ``if``/``while`` condition negated, an integer constant changed by one, ``True``
and ``False`` swapped, a ``return X`` turned into ``return None``, a ``continue``/``break``
swapped.  ``zip(..., strict=True)`` is not flipped (the lengths are equal by construction, so
the mutant is equivalent).  ``--sample N`` draws N of them per module (seeded), else all are run.

Each mutant is written into a private copy of the package (the worktree is never changed) and
the tests mapped to its module (:data:`TESTS`) run against it with ``pytest -x`` and a
per-test timeout: a failing test, an error or a timeout *kills* the mutant.  A mutant whose
source is unchanged after unparsing is skipped.  Survivors are listed with their line and the
changed code, to be judged (a test gap, or an equivalent mutant) and recorded.

The score is killed / run per module; the table goes to stdout and, with ``--json``, to a file.
"""

from __future__ import annotations

import argparse
import ast
import copy
import fnmatch
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: The modules the issue names, and the tests that guard each (run with -x against a mutant).
TESTS: dict[str, list[str]] = {
    "trisearch/algorithm/choose.py": ["tests/test_engine_choose.py", "tests/test_engine_bfs.py",
                                      "tests/test_mutation_gaps.py", "tests/test_engine_run.py"],
    "trisearch/algorithm/repulsion.py": ["tests/test_engine_choose.py",
                                         "tests/test_mutation_gaps.py"],
    "trisearch/algorithm/bfs.py": ["tests/test_engine_bfs.py", "tests/test_mutation_gaps.py",
                                   "tests/test_engine_choose.py"],
    "trisearch/algorithm/stop.py": ["tests/test_engine_run.py", "tests/test_mutation_gaps.py"],
    "trisearch/algorithm/priority.py": ["tests/test_engine_choose.py",
                                        "tests/test_engine_run.py",
                                        "tests/test_mutation_gaps.py"],
    "trisearch/algorithm/loop.py": ["tests/test_engine_run.py", "tests/test_mutation_gaps.py",
                                    "tests/test_engine_choose.py", "tests/test_engine_cli.py",
                                    "tests/test_faults.py", "properties/test_collisions.py"],
    "trisearch/algorithm/checks.py": ["tests/test_engine_run.py", "tests/test_mutation_gaps.py",
                                      "tests/test_faults.py"],
    "trisearch/algorithm/faults.py": ["tests/test_faults.py", "properties/test_faults.py"],
    "trisearch/verify/continuous.py": ["tests/test_mutation_gaps.py",
                                       "properties/test_collisions.py"],
    "trisearch/verify/checks.py": ["tests/test_mutation_gaps.py", "tests/test_verify_map.py",
                                   "tests/test_faults.py", "properties/test_suite_can_fail.py"],
    "trisearch/verify/cases.py": ["tests/test_verify_map.py", "tests/test_mutation_gaps.py",
                                  "tests/test_faults.py"],
    "trisearch/verify/onmap.py": ["tests/test_verify_map.py", "tests/test_mutation_gaps.py",
                                  "tests/test_faults.py"],
    "trisearch/assumptions/passage.py": ["tests/test_assumptions.py",
                                         "tests/test_mutation_gaps.py",
                                         "tests/test_rosmap.py", "tests/test_check_real_maps.py"],
    "trisearch/assumptions/curvature.py": ["tests/test_assumptions.py",
                                           "tests/test_mutation_gaps.py",
                                           "tests/test_rosmap.py",
                                           "tests/test_check_real_maps.py"],
    "trisearch/markov/chain.py": ["tests/test_markov.py", "tests/test_mutation_gaps.py",
                                  "properties/test_markov_properties.py"],
}

_CMP_SWAP = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt,
             ast.Eq: ast.NotEq, ast.NotEq: ast.Eq, ast.In: ast.NotIn, ast.NotIn: ast.In,
             ast.Is: ast.IsNot, ast.IsNot: ast.Is}
_BIN_SWAP = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult,
             ast.FloorDiv: ast.Mult, ast.Mod: ast.Mult}


@dataclass
class Mutant:
    """One mutation: module, index of the point, line, what changed, and the outcome."""

    module: str
    index: int
    line: int
    kind: str
    before: str
    after: str
    outcome: str = ""  # killed / survived / timeout / skipped
    seconds: float = 0.0
    note: str = ""  # e.g. the code at the point was fixed after this mutant revealed a bug


class _Points(ast.NodeVisitor):
    """Collect mutation points as (node path, kind) in a deterministic walk."""

    def __init__(self) -> None:
        self.points: list[tuple[int, str, int]] = []  # (node id in walk, kind, line)
        self._n = 0

    def generic_visit(self, node: ast.AST) -> None:
        nid = self._n
        self._n += 1
        if isinstance(node, ast.keyword) and node.arg == "strict":
            node.value._equivalent = True  # zip(strict=...) on equal lengths: equivalent
        for kind in ([] if getattr(node, "_equivalent", False) else _kinds(node)):
            self.points.append((nid, kind, getattr(node, "lineno", 0)))
        super().generic_visit(node)


def _kinds(node: ast.AST) -> list[str]:
    out: list[str] = []
    if isinstance(node, ast.Compare):
        out += [f"cmp{i}" for i, op in enumerate(node.ops) if type(op) in _CMP_SWAP]
    elif isinstance(node, ast.BinOp) and type(node.op) in _BIN_SWAP:
        out.append("binop")
    elif isinstance(node, ast.AugAssign) and type(node.op) in _BIN_SWAP:
        out.append("augop")
    elif isinstance(node, ast.BoolOp):
        out.append("boolop")
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
        out.append("drop-not")
    elif isinstance(node, (ast.If, ast.While, ast.IfExp)):
        out.append("negate-cond")
    elif isinstance(node, ast.Constant):
        if isinstance(node.value, bool):
            out.append("flip-bool")
        elif isinstance(node.value, int):
            out.append("int+1")
    elif isinstance(node, ast.Return) and node.value is not None and not (
            isinstance(node.value, ast.Constant) and node.value.value is None):
        out.append("return-none")
    elif isinstance(node, (ast.Continue, ast.Break)):
        out.append("swap-jump")
    return out


class _Apply(ast.NodeTransformer):
    def __init__(self, target: int, kind: str) -> None:
        self.target, self.kind, self._n = target, kind, 0
        self.done = False

    def generic_visit(self, node: ast.AST) -> ast.AST:
        nid = self._n
        self._n += 1
        if nid == self.target and not self.done:
            self.done = True
            node = _mutate(node, self.kind)
            return node
        return super().generic_visit(node)


def _mutate(node: ast.AST, kind: str) -> ast.AST:
    if kind.startswith("cmp"):
        i = int(kind[3:])
        node.ops[i] = _CMP_SWAP[type(node.ops[i])]()
    elif kind in ("binop", "augop"):
        node.op = _BIN_SWAP[type(node.op)]()
    elif kind == "boolop":
        node.op = ast.Or() if isinstance(node.op, ast.And) else ast.And()
    elif kind == "drop-not":
        return node.operand
    elif kind == "negate-cond":
        node.test = ast.UnaryOp(op=ast.Not(), operand=node.test)
    elif kind == "flip-bool":
        node.value = not node.value
    elif kind == "int+1":
        node.value = node.value + 1
    elif kind == "return-none":
        node.value = ast.Constant(value=None)
    elif kind == "swap-jump":
        return ast.Break() if isinstance(node, ast.Continue) else ast.Continue()
    return node


def _strip_docstrings(tree: ast.Module) -> None:
    """Docstrings are not code: drop them so that no point lands in them (doctests aside)."""
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(body, list) and body and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)):
            body[0] = ast.Expr(value=ast.Constant(value="doc"))


def mutation_points(source: str) -> list[tuple[int, str, int]]:
    """All mutation points of a module's source (annotations excluded)."""
    tree = ast.parse(source)
    _strip_docstrings(tree)
    _drop_annotations(tree)
    v = _Points()
    v.visit(tree)
    return v.points


def _drop_annotations(tree: ast.Module) -> None:
    """Annotations are not run (``from __future__ import annotations``): blank them so no
    point lands in them."""
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            node.returns = None
            for a in node.args.args + node.args.kwonlyargs + node.args.posonlyargs:
                a.annotation = None
            if node.args.vararg:
                node.args.vararg.annotation = None
            if node.args.kwarg:
                node.args.kwarg.annotation = None
        elif isinstance(node, ast.AnnAssign):
            node.annotation = ast.Name(id="object", ctx=ast.Load())


def make_mutant(source: str, point: tuple[int, str, int]) -> tuple[str, str, str]:
    """(mutated source, the original line, the mutated line) for one point."""
    tree = ast.parse(source)
    _strip_docstrings(tree)
    _drop_annotations(tree)
    base = ast.unparse(copy.deepcopy(tree))
    t = _Apply(point[0], point[1])
    mutated = ast.fix_missing_locations(t.visit(tree))
    new = ast.unparse(mutated)
    line = point[2]
    src_lines = source.splitlines()
    before = src_lines[line - 1].strip() if 0 < line <= len(src_lines) else ""
    diff = [b for a, b in zip(base.splitlines(), new.splitlines(), strict=False) if a != b]
    return (new if new != base else ""), before, (diff[0].strip() if diff else "")


def _copy_tree(dest: Path) -> None:
    for name in ("trisearch", "tests", "properties", "examples", "reports", "spec"):
        shutil.copytree(ROOT / name, dest / name, ignore=shutil.ignore_patterns(
            "__pycache__", "*.sqlite*", "paper"))
    for name in ("conftest.py", "pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, dest / name)


def run_mutant(work: Path, m: Mutant, source: str, tests: list[str], timeout: int) -> None:
    """Write the mutant into ``work``, run its tests, restore the module; set the outcome."""
    target = work / m.module
    original = target.read_text()
    target.write_text(source)
    env = dict(os.environ, PYTHONPATH=str(work), PYTHONDONTWRITEBYTECODE="1",
               TRISEARCH_COUNTEREXAMPLES=str(work / "ce"))
    t0 = time.perf_counter()
    try:
        proc = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p",
                               "no:cacheprovider", f"--timeout={timeout}", *tests],
                              cwd=work, env=env, capture_output=True, text=True,
                              timeout=timeout * 4)
        if proc.returncode == 0:
            m.outcome = "survived"
        elif proc.returncode in (1, 2, 3):
            m.outcome = "timeout" if "Timeout" in proc.stdout else "killed"
        else:
            m.outcome = "killed"
    except subprocess.TimeoutExpired:
        m.outcome = "timeout"
    finally:
        target.write_text(original)
    m.seconds = round(time.perf_counter() - t0, 1)


def _baseline(work: Path, tests: list[str], timeout: int) -> list[str]:
    """Run the tests on the unmutated code.  Tests that fail there would count every mutant as
    killed: they are deselected from every mutant's run, and listed."""
    env = dict(os.environ, PYTHONPATH=str(work), PYTHONDONTWRITEBYTECODE="1",
               TRISEARCH_COUNTEREXAMPLES=str(work / "ce"))
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-rf", "-p", "no:cacheprovider",
                           f"--timeout={timeout}", *tests], cwd=work, env=env,
                          capture_output=True, text=True)
    failing = [line.split()[1] for line in proc.stdout.splitlines()
               if line.startswith("FAILED ")]
    if proc.returncode != 0 and not failing:
        sys.exit("mutation.py: the unmutated code does not run its tests:\n"
                 + "\n".join(proc.stdout.splitlines()[-15:]))
    print(f"baseline: the unmutated code passes {len(tests)} test files"
          + (f" except {len(failing)} test(s), deselected: {', '.join(failing)}" if failing
             else ""), flush=True)
    return failing


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sample", type=int, default=0, help="mutants per module (0: all)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--modules", nargs="*", default=["*"], metavar="GLOB")
    ap.add_argument("--timeout", type=int, default=60, help="per-test timeout (s)")
    ap.add_argument("--json", type=Path, help="write every mutant and the table here")
    ap.add_argument("--list", action="store_true", help="only count mutation points")
    ap.add_argument("--rerun", type=Path, metavar="FILE.json",
                    help="re-run only the survivors of an earlier --json result (after tests "
                    "were added) and print the combined table")
    ap.add_argument("--fixed", action="store_true",
                    help="with --rerun: a survivor whose code was fixed since (same kind of "
                    "point, same index) is re-run as the mutant now at its point")
    args = ap.parse_args()
    if args.rerun:
        return _rerun(args)
    modules = [m for m in TESTS if any(fnmatch.fnmatch(m, g) or g in m for g in args.modules)]
    rng = random.Random(args.seed)
    plan: list[tuple[Mutant, str]] = []
    for mod in modules:
        src = (ROOT / mod).read_text()
        points = mutation_points(src)
        if args.list:
            print(f"{mod}: {len(points)} mutation points")
            continue
        chosen = sorted(rng.sample(range(len(points)), min(args.sample, len(points)))
                        if args.sample else range(len(points)))
        for k in chosen:
            new, before, after = make_mutant(src, points[k])
            m = Mutant(mod, k, points[k][2], points[k][1], before, after)
            if not new:
                m.outcome = "skipped"
            plan.append((m, new))
    if args.list:
        return
    with tempfile.TemporaryDirectory(prefix="trisearch-mutants-") as tmp:
        work = Path(tmp)
        _copy_tree(work)
        broken = _baseline(work, sorted({t for m, _ in plan for t in TESTS[m.module]}),
                           args.timeout)
        deselect = [f"--deselect={t}" for t in broken]
        for n, (m, new) in enumerate(plan, 1):
            if m.outcome != "skipped":
                run_mutant(work, m, new, TESTS[m.module] + deselect, args.timeout)
            print(f"[{n}/{len(plan)}] {m.outcome:8} {m.module}:{m.line} {m.kind}: {m.after[:90]}",
                  flush=True)
    _table([m for m, _ in plan], args)


def _rerun(args: argparse.Namespace) -> None:
    old = [Mutant(**m) for m in json.loads(args.rerun.read_text())["mutants"]]
    plan: list[tuple[Mutant, str]] = []
    for m in old:
        if m.outcome == "survived" and any(fnmatch.fnmatch(m.module, g) or g in m.module
                                           for g in args.modules):
            src = (ROOT / m.module).read_text()
            point = mutation_points(src)[m.index]
            new, before, after = make_mutant(src, point)
            if after != m.after:
                if not args.fixed or point[1] != m.kind:
                    sys.exit(f"mutation.py: {m.module} changed since {args.rerun}; run afresh "
                             f"(or --fixed, if only the mutated code was fixed)")
                # the survivor revealed a bug and the code at its point was fixed: the mutant
                # at that point now is (in general) the old code, which the new test must kill
                m.note = f"code fixed after this mutant; re-run as {after[:120]!r}"
                print(f"fixed point {m.module}:{m.line}: now {after[:90]}", flush=True)
            plan.append((m, new))
    with tempfile.TemporaryDirectory(prefix="trisearch-mutants-") as tmp:
        work = Path(tmp)
        _copy_tree(work)
        broken = _baseline(work, sorted({t for m, _ in plan for t in TESTS[m.module]}),
                           args.timeout)
        for n, (m, new) in enumerate(plan, 1):
            run_mutant(work, m, new, TESTS[m.module] + [f"--deselect={t}" for t in broken],
                       args.timeout)
            print(f"[{n}/{len(plan)}] {m.outcome:8} {m.module}:{m.line} {m.kind}: "
                  f"{m.after[:90]}", flush=True)
    _table(old, args)


def _table(mutants: list[Mutant], args: argparse.Namespace) -> None:
    rows = []
    print(f"\n{'module':<38} {'run':>4} {'killed':>6} {'timeout':>7} {'survived':>8} "
          f"{'score':>6}")
    for mod in dict.fromkeys(m.module for m in mutants):
        ms = [m for m in mutants if m.module == mod and m.outcome != "skipped"]
        k = sum(m.outcome == "killed" for m in ms)
        t = sum(m.outcome == "timeout" for m in ms)
        s = sum(m.outcome == "survived" for m in ms)
        score = 100.0 * (k + t) / len(ms) if ms else float("nan")
        rows.append({"module": mod, "run": len(ms), "killed": k, "timeout": t, "survived": s,
                     "score_pct": round(score, 1)})
        print(f"{mod:<38} {len(ms):>4} {k:>6} {t:>7} {s:>8} {score:>5.1f}%")
    print("\nsurvivors (a test gap, or equivalent: judge each):")
    for m in mutants:
        if m.outcome == "survived":
            print(f"  {m.module}:{m.line} [{m.kind}] {m.before[:70]!r} -> {m.after[:70]!r}")
    if args.json:
        args.json.write_text(json.dumps({"command": " ".join(sys.argv), "table": rows,
                                         "mutants": [asdict(m) for m in mutants]}, indent=1))


if __name__ == "__main__":
    main()
