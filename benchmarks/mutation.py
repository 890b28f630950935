"""Mutation testing of the core: how many deliberately broken programs does the suite catch?

    python benchmarks/mutation.py [--sample N] [--seed S | --fresh] [--modules GLOB ...]
                                  [--timeout T] [--json FILE] [--list]
                                  [--rerun FILE [--fixed]] [--resume FILE]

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

The score is killed / non-equivalent per module (survivors judged equivalent by hand carry
``judgement: "equivalent: why"`` in the JSON); the table goes to stdout and, with ``--json``, to
a file.

``--fresh`` is the honest measurement (issue 27): it draws a seed no recorded result used
(``benchmarks/mutation-results*.json`` keep their seeds), samples 3 mutants per module of
:data:`FRESH_MODULES` and writes the seed down before the first mutant runs, so the score it
prints is the suite's on mutants no test was written against.  Kernel mutants run with
``NUMBA_DISABLE_JIT=1`` (the Python the kernel is written in; the JIT would reuse a caller's
stale cache).  A hang: the per-test ``--timeout`` is short; a test it stops is run again alone
with the suite's 300 s timeout, and the mutant counts as killed (``timeout``) only if it fails
or times out there too, else it is ``slow`` and counts as a survivor.  A kill counts only by a
test that passes on the unmutated code.
"""

from __future__ import annotations

import argparse
import ast
import copy
import fnmatch
import json
import os
import random
import secrets
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

_KERNEL_TESTS = ["tests/test_kernel.py", "tests/test_kernel_faults.py",
                 "tests/test_kernel_summary.py", "properties/test_differential.py"]

#: The modules the issue names, and the tests that guard each (run with -x against a mutant).
TESTS: dict[str, list[str]] = {
    "trisearch/algorithm/choose.py": ["tests/test_engine_choose.py", "tests/test_engine_bfs.py",
                                      "tests/test_mutation_gaps.py", "tests/test_engine_run.py"],
    "trisearch/algorithm/repulsion.py": ["tests/test_branch_gaps.py",
                                         "tests/test_engine_choose.py",
                                         "tests/test_mutation_gaps.py"],
    "trisearch/algorithm/bfs.py": ["tests/test_branch_gaps.py", "tests/test_engine_bfs.py",
                                   "tests/test_mutation_gaps.py", "tests/test_engine_choose.py"],
    "trisearch/algorithm/stop.py": ["tests/test_engine_run.py", "tests/test_mutation_gaps.py"],
    "trisearch/algorithm/priority.py": ["tests/test_engine_choose.py",
                                        "tests/test_engine_run.py",
                                        "tests/test_mutation_gaps.py"],
    "trisearch/algorithm/loop.py": ["tests/test_loop_edges.py", "tests/test_engine_run.py",
                                    "tests/test_mutation_gaps.py",
                                    "tests/test_engine_choose.py", "tests/test_engine_cli.py",
                                    "tests/test_faults.py", "properties/test_collisions.py"],
    "trisearch/algorithm/checks.py": ["tests/test_engine_run.py", "tests/test_mutation_gaps.py",
                                      "tests/test_faults.py"],
    "trisearch/algorithm/faults.py": ["tests/test_value_objects.py", "tests/test_branch_gaps.py",
                                      "tests/test_faults.py", "properties/test_faults.py"],
    "trisearch/verify/continuous.py": ["tests/test_verify_edges.py", "tests/test_mutation_gaps.py",
                                       "properties/test_collisions.py"],
    "trisearch/verify/checks.py": ["tests/test_verify_edges.py", "tests/test_mutation_gaps.py",
                                   "tests/test_verify_map.py",
                                   "tests/test_faults.py", "properties/test_suite_can_fail.py"],
    "trisearch/verify/cases.py": ["tests/test_value_objects.py", "tests/test_verify_map.py",
                                  "tests/test_mutation_gaps.py", "tests/test_faults.py"],
    # Case itself (its validation) lives below the strategies that draw it since issue 27
    "trisearch/_strategies/case.py": ["tests/test_value_objects.py", "tests/test_verify_map.py",
                                      "tests/test_mutation_gaps.py", "tests/test_faults.py"],
    "trisearch/verify/onmap.py": ["tests/test_verify_map.py", "tests/test_mutation_gaps.py",
                                  "tests/test_faults.py"],
    "trisearch/assumptions/passage.py": ["tests/test_assumptions.py",
                                         "tests/test_mutation_gaps.py",
                                         "tests/test_passage_pruning.py",
                                         "tests/test_rosmap.py", "tests/test_check_real_maps.py"],
    "trisearch/assumptions/erosion.py": ["tests/test_assumptions.py",
                                         "tests/test_mutation_gaps.py",
                                         "tests/test_passages_as_drawn.py"],
    "trisearch/assumptions/curvature.py": ["tests/test_assumptions.py",
                                           "tests/test_mutation_gaps.py",
                                           "tests/test_rosmap.py",
                                           "tests/test_check_real_maps.py"],
    "trisearch/markov/chain.py": ["tests/test_markov.py", "tests/test_mutation_gaps.py",
                                  "properties/test_markov_properties.py"],
    "trisearch/algorithm/knowledge.py": ["tests/test_knowledge_edges.py",
                                         "tests/test_engine_run.py", "tests/test_engine_bfs.py",
                                         "properties/test_absorption.py"],
    "trisearch/algorithm/communication.py": ["tests/test_engine_run.py",
                                             "tests/test_faults.py",
                                             "properties/test_absorption.py"],
    "trisearch/algorithm/motion.py": ["tests/test_motion_edges.py", "tests/test_engine_motion.py",
                                      "tests/test_clearance.py",
                                      "tests/test_engine_run.py",
                                      "tests/test_mutation_gaps.py"],
    "trisearch/algorithm/clearance.py": ["tests/test_motion_edges.py", "tests/test_clearance.py",
                                         "tests/test_faults.py",
                                         "tests/test_engine_run.py"],
    # the kernel is tested through the differential property (kernel == reference); its
    # mutants run with NUMBA_DISABLE_JIT=1 (see run_mutant)
    "trisearch/kernel/_search.py": _KERNEL_TESTS,
    "trisearch/kernel/_motion.py": _KERNEL_TESTS,
}

#: the modules a ``--fresh`` sample draws from (issue 27): algorithm/ (choose, bfs, loop and
#: its helpers, faults, clearance), the kernel's search, verify/, 2.4, 2.8, the Markov chain
FRESH_MODULES = [
    "trisearch/algorithm/choose.py", "trisearch/algorithm/bfs.py",
    "trisearch/algorithm/loop.py", "trisearch/algorithm/stop.py",
    "trisearch/algorithm/priority.py", "trisearch/algorithm/repulsion.py",
    "trisearch/algorithm/checks.py", "trisearch/algorithm/knowledge.py",
    "trisearch/algorithm/communication.py", "trisearch/algorithm/motion.py",
    "trisearch/algorithm/faults.py", "trisearch/algorithm/clearance.py",
    "trisearch/kernel/_search.py", "trisearch/kernel/_motion.py",
    "trisearch/verify/onmap.py", "trisearch/verify/checks.py",
    "trisearch/verify/continuous.py", "trisearch/verify/cases.py",
    "trisearch/_strategies/case.py",
    "trisearch/assumptions/passage.py", "trisearch/assumptions/curvature.py",
    "trisearch/markov/chain.py",
]
#: the suite's per-test timeout (pyproject.toml, pytest-timeout): a hang fails the suite only
#: through it, so a mutant's short per-test timeout is confirmed against it (see _confirm_hang)
SUITE_TIMEOUT = 300
#: wall-time limit of one mutant's test run in all (each test has its own timeout besides)
WALL = 3 * 3600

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
    outcome: str = ""  # killed / survived / timeout (a confirmed hang) / slow / skipped /
    # unclear (the whole run passed its wall-time limit: not decided)
    seconds: float = 0.0
    note: str = ""  # e.g. the code at the point was fixed after this mutant revealed a bug
    judgement: str = ""  # a survivor, judged by hand: "equivalent: why" or "gap: what kind"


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
    """The package, its tests and data; numba's cache (``*.nbi``/``*.nbc``, mtimes kept) goes
    too, so that a mutant outside the kernel does not recompile it (a kernel mutant runs with
    the JIT off, so a stale cache of a caller cannot hide it)."""
    for name in ("trisearch", "tests", "properties", "examples", "reports", "spec"):
        shutil.copytree(ROOT / name, dest / name, ignore=shutil.ignore_patterns(
            "*.pyc", "*.sqlite*", "paper"))
    for name in ("conftest.py", "pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, dest / name)


def _env(work: Path, module: str) -> dict[str, str]:
    env = dict(os.environ, PYTHONPATH=str(work), PYTHONDONTWRITEBYTECODE="1",
               TRISEARCH_COUNTEREXAMPLES=str(work / "ce"))
    if module.startswith("trisearch/kernel/"):
        env["NUMBA_DISABLE_JIT"] = "1"  # the mutated kernel runs as the Python it is written in
    return env


def _pytest(work: Path, module: str, tests: list[str], timeout: int,
            wall: float) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
                           "-n", "0", f"--timeout={timeout}", *tests], cwd=work,
                          env=_env(work, module), capture_output=True, text=True, timeout=wall)


def _timed_out(stdout: str) -> list[str]:
    """The test ids pytest-timeout stopped (the ``-ra`` summary lines)."""
    return [line.split()[1] for line in stdout.splitlines()
            if line.startswith("FAILED ") and "Timeout" in line]


def _failed(stdout: str) -> list[str]:
    """The test ids that failed or errored (the ``-ra`` summary lines)."""
    return [line.split()[1] for line in stdout.splitlines()
            if line.startswith(("FAILED ", "ERROR ")) and len(line.split()) > 1]


class Baseline:
    """Which tests pass on the unmutated code, asked lazily: a mutant counts as killed only by
    a test that passes without it.  A test that fails (or times out) on the unmutated code is
    deselected from every later run of its environment (the kernel's mutants run with the JIT
    off), and listed."""

    def __init__(self, work: Path, timeout: int) -> None:
        self.work, self.timeout = work, timeout
        self.passes: dict[tuple[bool, str], bool] = {}

    def ok(self, module: str, test: str) -> bool:
        key = (module.startswith("trisearch/kernel/"), test)
        if key not in self.passes:
            try:
                proc = _pytest(self.work, module, [test], self.timeout, wall=self.timeout * 2)
                self.passes[key] = proc.returncode == 0
            except subprocess.TimeoutExpired:
                self.passes[key] = False
            if not self.passes[key]:
                print(f"baseline: {test} fails on the unmutated code"
                      f"{' (NUMBA_DISABLE_JIT=1)' if key[0] else ''}: deselected", flush=True)
        return self.passes[key]

    def deselect(self, module: str) -> list[str]:
        kernel = module.startswith("trisearch/kernel/")
        return [f"--deselect={t}" for (k, t), ok in self.passes.items() if k == kernel and not ok]

    def broken(self) -> list[str]:
        return sorted(f"{t}{' (JIT off)' if k else ''}" for (k, t), ok in self.passes.items()
                      if not ok)


def run_mutant(work: Path, m: Mutant, source: str, tests: list[str], timeout: int,
               base: Baseline) -> None:
    """Write the mutant into ``work``, run its tests, restore the module; set the outcome.

    A failing test or an error kills the mutant, if that test passes on the unmutated code
    (else it is deselected and the mutant's tests run again).  A test stopped by the short
    per-test ``timeout`` kills it only if the suite would fail too: that test is run again
    alone with the suite's own timeout (:data:`SUITE_TIMEOUT`); if it fails or times out again
    the outcome is ``timeout`` (a hang the suite catches), if it passes the mutant is ``slow``
    (it only makes the test slower: the suite passes, so it counts as a survivor)."""
    target = work / m.module
    original = target.read_text()
    t0 = time.perf_counter()
    slow: list[str] = []  # tests this mutant only slows down: the suite runs them to the end
    try:
        while True:
            target.write_text(source)
            try:
                proc = _pytest(work, m.module, tests + base.deselect(m.module)
                               + [f"--deselect={t}" for t in slow], timeout, wall=WALL)
            except subprocess.TimeoutExpired:
                # no test was stopped by its own timeout: the files are only slow in all (a
                # loaded machine), which the suite survives; undecided, --resume runs it again
                m.outcome = "unclear"
                m.note = f"the test run exceeded {WALL} s of wall time in all"
                return
            if proc.returncode == 0:
                m.outcome = "slow" if slow else "survived"
                return
            if proc.returncode in (4, 5):  # usage error / nothing collected: the driver's fault
                sys.exit("mutation.py: pytest could not run the tests:\n" + proc.stdout[-2000:])
            hung, failed = _timed_out(proc.stdout), _failed(proc.stdout)
            if hung:
                m.outcome = _confirm_hang(work, m, hung[0])
                if m.outcome == "slow":
                    slow.append(hung[0])
                    continue
            else:
                m.outcome, m.note = "killed", f"by {failed[0] if failed else '(collection)'}"
            target.write_text(original)
            if not failed or base.ok(m.module, failed[0]):
                return
    finally:
        target.write_text(original)
        m.seconds = round(time.perf_counter() - t0, 1)


def _confirm_hang(work: Path, m: Mutant, test: str) -> str:
    try:
        proc = _pytest(work, m.module, [test], SUITE_TIMEOUT, wall=SUITE_TIMEOUT * 1.5)
    except subprocess.TimeoutExpired:
        proc = None
    if proc is not None and proc.returncode == 0:
        m.note = f"{test} timed out at the short timeout but passes within {SUITE_TIMEOUT} s"
        return "slow"
    how = "timed out" if proc is None or _timed_out(proc.stdout) else "failed"
    m.note = f"{test} {how} again with the suite's {SUITE_TIMEOUT} s timeout"
    return "timeout"


def used_seeds() -> list[int]:
    """Every seed a recorded result used: the ``seed``/``used_seeds`` fields of
    ``benchmarks/mutation-results*.json`` and the ``--seed`` of their commands (the first two
    results, seeds 2026 and 2027, were recorded before ``seed`` was; their fields were added)."""
    seeds: set[int] = set()
    for f in sorted((ROOT / "benchmarks").glob("mutation-results*.json")):
        d = json.loads(f.read_text())
        seeds.update(int(x) for x in d.get("used_seeds", []))
        if d.get("seed") is not None:
            seeds.add(int(d["seed"]))
        words = d.get("command", "").split()
        seeds.update(int(words[i + 1]) for i, w in enumerate(words[:-1]) if w == "--seed")
    return sorted(seeds)


def _fresh_seed(used: list[int]) -> int:
    """A seed no recorded run used, drawn from the OS (so no one can have written tests for
    it in advance); it is written down before the first mutant runs."""
    while True:
        seed = secrets.randbelow(10**6)
        if seed not in used:
            return seed


def _record(path: Path, args: argparse.Namespace, mutants: list[Mutant],
            rows: list[dict] | None, used: list[int]) -> None:
    path.write_text(json.dumps({
        "command": " ".join(sys.argv), "seed": args.seed, "fresh": bool(args.fresh),
        "used_seeds": sorted(set(used) | {args.seed}), "sample_per_module": args.sample,
        "modules": list(dict.fromkeys(m.module for m in mutants)),
        "per_test_timeout": args.timeout, "suite_timeout": SUITE_TIMEOUT,
        "deselected": getattr(args, "broken", []),
        "table": rows or [], "mutants": [asdict(m) for m in mutants]}, indent=1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sample", type=int, default=0, help="mutants per module (0: all)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--fresh", action="store_true",
                    help="draw a seed never used by a recorded result (benchmarks/"
                    "mutation-results*.json), sample FRESH_MODULES (3 per module unless "
                    "--sample), and record the seed in --json (default benchmarks/"
                    "mutation-results-seed<S>.json) before the first mutant runs")
    ap.add_argument("--modules", nargs="*", default=None, metavar="GLOB")
    ap.add_argument("--timeout", type=int, default=60, help="per-test timeout (s)")
    ap.add_argument("--json", type=Path, help="write every mutant and the table here")
    ap.add_argument("--list", action="store_true", help="only count mutation points")
    ap.add_argument("--rerun", type=Path, metavar="FILE.json",
                    help="re-run only the survivors of an earlier --json result (after tests "
                    "were added) and print the combined table")
    ap.add_argument("--resume", type=Path, metavar="FILE.json",
                    help="finish an interrupted run: the same seed, sample and modules as "
                    "FILE records; mutants with an outcome are kept, the rest are run")
    ap.add_argument("--fixed", action="store_true",
                    help="with --rerun: a survivor whose code was fixed since (same kind of "
                    "point, same index) is re-run as the mutant now at its point")
    args = ap.parse_args()
    if args.rerun:
        args.modules = args.modules or ["*"]
        return _rerun(args)
    used = used_seeds()
    done: dict[tuple[str, int], Mutant] = {}
    if args.resume:
        data = json.loads(args.resume.read_text())
        args.seed, args.fresh = data["seed"], data.get("fresh", False)
        args.sample, args.json = data.get("sample_per_module", 0), args.resume
        args.timeout = data.get("per_test_timeout", args.timeout)
        done = {(m["module"], m["index"]): Mutant(**m) for m in data["mutants"]
                if m["outcome"] and m["outcome"] != "unclear"}
        print(f"resuming seed {args.seed}: {len(done)} of {len(data['mutants'])} mutants done",
              flush=True)
    elif args.fresh:
        if "--seed" in sys.argv:
            sys.exit("mutation.py: --fresh draws its own seed; drop --seed")
        args.seed = _fresh_seed(used)
        args.sample = args.sample or 3
        args.json = args.json or ROOT / "benchmarks" / f"mutation-results-seed{args.seed}.json"
        print(f"fresh seed {args.seed} (used before: {', '.join(map(str, used))}); "
              f"results in {args.json}", flush=True)
    pool = FRESH_MODULES if args.fresh else list(TESTS)
    if args.resume and data.get("modules"):
        pool, args.modules = data["modules"], None
    globs = args.modules or ["*"]
    modules = [m for m in pool if any(fnmatch.fnmatch(m, g) or g in m for g in globs)]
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
            if (mod, k) in done:
                if done[mod, k].after != m.after:
                    sys.exit(f"mutation.py: {mod} changed since {args.resume}; the sample "
                             f"cannot be resumed")
                m = done[mod, k]
            plan.append((m, new))
    if args.list:
        return
    if args.json:
        _record(args.json, args, [m for m, _ in plan], None, used)  # the seed is used now
    with tempfile.TemporaryDirectory(prefix="trisearch-mutants-") as tmp:
        work = Path(tmp)
        _copy_tree(work)
        base = Baseline(work, args.timeout)
        for n, (m, new) in enumerate(plan, 1):
            if (m.module, m.index) in done:
                continue
            if m.outcome != "skipped":
                run_mutant(work, m, new, TESTS[m.module], args.timeout, base)
            print(f"[{n}/{len(plan)}] {m.outcome:8} {m.seconds:6.1f}s {m.module}:{m.line} "
                  f"{m.kind}: {m.after[:90]}", flush=True)
            if args.json:
                _record(args.json, args, [m for m, _ in plan], None, used)
        args.broken = base.broken()
    _table([m for m, _ in plan], args, used)


def _rerun(args: argparse.Namespace) -> None:
    data = json.loads(args.rerun.read_text())
    old = [Mutant(**m) for m in data["mutants"]]
    plan: list[tuple[Mutant, str]] = []
    for m in old:
        if m.outcome in ("survived", "slow") and any(fnmatch.fnmatch(m.module, g) or g in m.module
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
    args.seed, args.fresh = data.get("seed"), data.get("fresh", False)
    args.sample = data.get("sample_per_module", 0)
    used = data.get("used_seeds", [])
    with tempfile.TemporaryDirectory(prefix="trisearch-mutants-") as tmp:
        work = Path(tmp)
        _copy_tree(work)
        base = Baseline(work, args.timeout)
        for n, (m, new) in enumerate(plan, 1):
            run_mutant(work, m, new, TESTS[m.module], args.timeout, base)
            print(f"[{n}/{len(plan)}] {m.outcome:8} {m.module}:{m.line} {m.kind}: "
                  f"{m.after[:90]}", flush=True)
        args.broken = base.broken()
    if args.json:
        args.before = data.get("before", data.get("table"))
    _table(old, args, used)


def _table(mutants: list[Mutant], args: argparse.Namespace, used: list[int]) -> None:
    """Per module: run, killed, timeout (a hang the suite's timeout catches), survived (slow
    included), equivalent (survivors judged so, ``judgement`` starting with "equivalent"), and
    the score killed / non-equivalent."""
    rows = []
    print(f"\n{'module':<38} {'run':>4} {'killed':>6} {'timeout':>7} {'survived':>8} "
          f"{'equiv':>5} {'score':>6}")
    groups = list(dict.fromkeys(m.module for m in mutants)) + ["all"]
    for mod in groups:
        ms = [m for m in mutants if (mod == "all" or m.module == mod)
              and m.outcome not in ("skipped", "unclear", "")]
        k = sum(m.outcome == "killed" for m in ms)
        t = sum(m.outcome == "timeout" for m in ms)
        s = sum(m.outcome in ("survived", "slow") for m in ms)
        e = sum(m.outcome in ("survived", "slow") and m.judgement.startswith("equivalent")
                for m in ms)
        score = 100.0 * (k + t) / (len(ms) - e) if len(ms) > e else float("nan")
        rows.append({"module": mod, "run": len(ms), "killed": k, "timeout": t, "survived": s,
                     "equivalent": e, "score_pct": round(score, 1)})
        print(f"{mod:<38} {len(ms):>4} {k:>6} {t:>7} {s:>8} {e:>5} {score:>5.1f}%")
    pending = [m for m in mutants if m.outcome in ("unclear", "")]
    if pending:
        print(f"not decided (not in the score; --resume runs them): {len(pending)}")
    print("\nsurvivors (a test gap, or equivalent: judge each):")
    for m in mutants:
        if m.outcome in ("survived", "slow"):
            print(f"  {m.module}:{m.line} [{m.kind}] {m.before[:70]!r} -> {m.after[:70]!r}"
                  + (f" ({m.outcome})" if m.outcome == "slow" else "")
                  + (f"  -- {m.judgement}" if m.judgement else ""))
    if args.json:
        _record(args.json, args, mutants, rows, used)
        if getattr(args, "before", None):  # a re-run keeps the first run's table
            data = json.loads(args.json.read_text())
            data["before"] = args.before
            args.json.write_text(json.dumps(data, indent=1))


if __name__ == "__main__":
    main()
