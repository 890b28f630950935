"""Documentation that is tested (issue 25): every command in README.md and in every --help
epilog parses (no usage error, no abbreviated or unknown option), every repository file it
reads exists, and the fast ones run, in a temporary copy of the repository's examples, without
exit 2.

The slow ones (sweeps, reports, verification) run too when ``TRISEARCH_DOCS_RUNS=N`` is set:
then their seeded-run counts are cut to N (``--runs``, and robot ranges to at most 2), e.g.
``TRISEARCH_DOCS_RUNS=2 pytest tests/test_docs_commands.py -m slow``.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import re
import shlex
import shutil
from pathlib import Path

import pytest

from trisearch.cli.main import build_parser, main

ROOT = Path(__file__).resolve().parent.parent

#: Top-level directories of the repository: a path starting with one is a repository file.
REPO_DIRS = ("examples", "reports", "spec", "properties", "trisearch", "docs", "benchmarks",
             "tests")

#: Namespace members that are files a command reads.
INPUTS = ("map", "config", "verification", "suite", "spec", "trace")


def _code_blocks(text: str) -> list[str]:
    blocks, inside, current = [], False, []
    for line in text.splitlines():
        if line.startswith("```"):
            if inside:
                blocks.append("\n".join(current))
            inside, current = not inside, []
        elif inside:
            current.append(line)
    return blocks


def _commands_in(block: str) -> list[str]:
    """The trisearch commands of a shell block: continuation lines joined, ``&&`` chains
    split, ``.venv/bin/`` dropped, comments removed."""
    joined = re.sub(r"\\\n\s*", " ", block)
    out = []
    for line in joined.splitlines():
        for part in line.split("&&"):
            part = part.strip()
            part = part.removeprefix(".venv/bin/")
            if part.startswith("trisearch ") or part == "trisearch":
                out.append(part)
    return out


def readme_commands(text: str | None = None) -> list[str]:
    """Every ``trisearch`` command of README.md: its code blocks, and the inline code spans
    that are whole commands (with an argument; no ``...`` or ``|`` placeholders: a bare
    `trisearch report` names the command)."""
    text = (ROOT / "README.md").read_text(encoding="utf-8") if text is None else text
    found = [c for b in _code_blocks(text) for c in _commands_in(b)]
    found += [s for s in re.findall(r"`(trisearch [^`\n]*)`", text)
              if "..." not in s and "|" not in s and len(s.split()) > 2]
    return list(dict.fromkeys(found))


def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return {"": parser, **sub.choices}


def epilog_commands() -> list[tuple[str, str]]:
    """(command, its example) for every example line of every ``--help`` epilog; the text
    after two spaces (the top-level help's explanations) is not part of the command."""
    out = []
    for name, parser in _subparsers().items():
        lines = (parser.epilog or "").replace("\\\n", " ").splitlines()
        for line in lines:
            text = re.split(r"\s{2,}", line.strip())[0]
            if text.startswith("trisearch "):
                out.append((name or "trisearch", text))
    return out


def _tokens(command: str) -> list[str]:
    return shlex.split(command, comments=True)[1:]


def problems(command: str, root: Path = ROOT) -> list[str]:
    """What is wrong with a documented command: a usage error (exit 2 while parsing, with
    its message) or a repository file it reads that does not exist under ``root``."""
    argv = _tokens(command)
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            args = build_parser().parse_args(argv)
    except SystemExit as exc:
        if exc.code == 0:  # --help, --version
            return []
        return [f"{command}: exit {exc.code}: {err.getvalue().strip()}"]
    out = []
    for name in INPUTS:
        value = getattr(args, name, None)
        if value is None or getattr(args, "command", None) is None:
            continue
        path = Path(str(value))
        if path.parts and path.parts[0] in REPO_DIRS and not (root / path).exists():
            out.append(f"{command}: {name} {value} does not exist in the repository")
    return out


def _all_commands() -> list[str]:
    return readme_commands() + [c for _, c in epilog_commands()]


def test_documented_commands_are_found() -> None:
    """The extraction itself: README's report example and every command's epilog are in."""
    commands = _all_commands()
    assert "trisearch report --builtin paper-fig1 --out out/paper-fig1" in commands
    have = {c.split()[1] for c in commands}
    assert {"check", "run", "replay", "verify", "markov", "compare", "paper", "report",
            "params", "deviations", "init-tests"} <= have


@pytest.mark.parametrize("command", sorted(set(_all_commands())))
def test_every_documented_command_parses_and_names_existing_files(command: str) -> None:
    assert problems(command) == []


def test_a_broken_example_is_caught() -> None:
    """The check fails on what the issue found: a missing example file, an abbreviated
    option, a value an option refuses, an option a command lacks."""
    assert problems("trisearch check examples/warehouse_005.yaml --config "
                    "examples/tb3_burger.toml")
    assert problems("trisearch verify --builtin paper-fig1 --robot 2")  # not --robots
    assert problems("trisearch run --builtin paper-fig1 --robots 1-3")
    assert problems("trisearch report --builtin paper-fig1 --out r --bogus 1")
    readme = "```\ntrisearch check --builtin paper-fig1 --max-witness 3\n```\n"
    assert [p for c in readme_commands(readme) for p in problems(c)]


# -- running the fast ones ---------------------------------------------------------------------
def _fast(command: str) -> bool:
    """Commands that take a second or two: check, params, init-tests, small Markov chains,
    and runs, without a picture or --suggest (those run in the slow test)."""
    argv = _tokens(command)
    verb = argv[0] if argv else ""
    if verb in ("check", "params", "init-tests"):
        return "--plot" not in argv and "--suggest" not in argv
    if verb == "markov":
        return "--example" in argv and "--plot" not in argv
    if verb == "run":
        return "--plot" not in argv and "--plot-robot" not in argv and "--engine" not in argv
    return False


def _workspace(tmp_path: Path) -> Path:
    """A temporary copy of what the examples read (examples/, spec/, the record)."""
    work = tmp_path / "clone"
    shutil.copytree(ROOT / "examples", work / "examples")
    shutil.copytree(ROOT / "spec", work / "spec")
    (work / "reports").mkdir()
    shutil.copy(ROOT / "reports" / "verification.json", work / "reports")
    return work


def _run(command: str, work: Path) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(_tokens(command))
    return code, err.getvalue()


def test_the_fast_documented_commands_run_without_exit_2(tmp_path: Path,
                                                           monkeypatch: pytest.MonkeyPatch
                                                           ) -> None:
    work = _workspace(tmp_path)
    monkeypatch.chdir(work)
    ran = []
    for command in dict.fromkeys(_all_commands()):
        if _fast(command) and not _missing_input(_tokens(command), work) \
                and not _placeholder(_tokens(command)):
            code, err = _run(command, work)
            assert code != 2, f"{command}: exit 2: {err.strip()}"
            ran.append(command)
    assert len(ran) >= 8, ran


def _placeholder(argv: list[str]) -> bool:
    """A token in capitals (MAP, DIR, N) stands for the reader's own value: not run."""
    return any(re.fullmatch(r"[A-Z][A-Z_|]*", t) for t in argv)


def _missing_input(argv: list[str], work: Path) -> bool:
    """Whether a file the command reads is absent (a placeholder such as my_floor.yaml, or a
    trace an earlier example writes when that one did not run)."""
    args = build_parser().parse_args(argv)
    return any(getattr(args, name, None) is not None
               and not (work / str(getattr(args, name))).exists() for name in INPUTS
               if name != "suite")


def _reduced(command: str, runs: int) -> list[str]:
    """The command with its seeded-run counts cut to ``runs`` and robot ranges to 1-2."""
    argv = _tokens(command)
    for i, tok in enumerate(argv[:-1]):
        if tok in ("--runs", "--examples", "--seeds", "--mc-runs"):
            argv[i + 1] = str(max(2, runs) if argv[0] == "deviations" else runs)
        if tok == "--robots" and argv[0] in ("verify", "compare", "report", "deviations"):
            argv[i + 1] = "1-2"
    if argv[0] in ("verify", "report", "compare", "paper", "deviations") \
            and not {"--runs", "--examples", "--seeds"} & set(argv):
        argv += ["--runs", str(runs if argv[0] != "deviations" else max(2, runs))]
    return argv


@pytest.mark.slow
@pytest.mark.skipif(not os.environ.get("TRISEARCH_DOCS_RUNS"),
                    reason="set TRISEARCH_DOCS_RUNS=N to run every documented command")
def test_every_documented_command_runs_with_reduced_runs(tmp_path: Path,
                                                         monkeypatch: pytest.MonkeyPatch
                                                         ) -> None:
    runs = int(os.environ["TRISEARCH_DOCS_RUNS"])
    work = _workspace(tmp_path)
    monkeypatch.chdir(work)
    for command in dict.fromkeys(_all_commands()):
        argv = _tokens(command)
        if not argv or argv[0] in ("paper",) or "--profile" in argv or "--scheduler" in argv \
                or _placeholder(argv) or _missing_input(argv, work):
            continue  # the whole comparison; the thorough suites; a cluster; a placeholder
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = main(_reduced(command, runs))
        assert code != 2, f"{command}: exit 2: {err.getvalue().strip()}"
