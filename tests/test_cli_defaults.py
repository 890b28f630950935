"""One spelling and one default per shared option across every subcommand (issue 14).

Every subparser is built and its options read back.  An option two commands share has the
same default and the same flag spelling in both, unless it is in EXCEPTIONS below, each with
the reason its --help gives (the README's "Defaults" section is the same table).
"""

from __future__ import annotations

import argparse
import io
import sys
from collections import defaultdict
from pathlib import Path

import pytest

from trisearch.cli.main import SUBCOMMANDS, build_parser, main
from trisearch.cli.progress import Progress, show_progress

ROOT = Path(__file__).resolve().parent.parent

#: dest -> {command: default} for the defaults that differ on purpose, and why.
EXCEPTIONS: dict[str, tuple[dict[str, object], str]] = {
    "robots": ({"run": 3, "markov": 1, "verify": "1-4", "compare": "1-13", "paper": "1-13",
                "report": "1,3", "deviations": "3,7,13"},
               "each command's workload: one run of the Figure 6 team; a chain exponential in "
               "robots; small counterexamples; the paper's range; a quick page; three points"),
    "situation": ({"run": 1, "markov": 1, "compare": "1", "report": 2, "verify": "1,2",
                   "deviations": "1,2"},
                  "report covers maps without targets; verify and deviations judge both rules"),
    "engine": ({"run": "reference", "verify": None, "compare": None, "paper": "kernel",
                "deviations": "kernel"},
               "run's trace records every choice only with the reference engine; sweeps need "
               "the compiled one; verify follows $TRISEARCH_ENGINE; compare's None is kernel, "
               "faults included"),
    "algorithms": ({"compare": "all", "verify": "s1,s2,s3", "report": "s1,s2,s3"},
                   "compare draws the paper's Figures 7-9 with the baselines"),
    "out": ({"verify": Path("verify-out"), "compare": None, "report": None,
             "paper": Path("reports/paper"), "deviations": Path("reports/paper/deviations")},
            "paper and deviations regenerate the committed reports; report needs --out"),
}

#: Options whose flag spelling every command that has them must share.
SPELLING = {"robots": "--robots", "situation": "--situation", "seed": "--seed",
            "engine": "--engine", "jobs": "--jobs", "runs": "--runs", "out": "--out",
            "max_loops": "--max-loops", "json": "--json", "force": "--force",
            "quiet": "--quiet", "algorithm": "--algorithm", "algorithms": "--algorithms",
            "max_vertices": "--max-vertices", "bfs_budget": "--bfs-budget",
            "config": "--config", "builtin": "--builtin"}

#: Hidden old spellings kept working.
ALIASES = {("compare", "--no-progress"), ("paper", "--no-progress"),
           ("deviations", "--situations"), ("verify", "--json-out")}


def _options() -> dict[str, dict[str, argparse.Action]]:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    out: dict[str, dict[str, argparse.Action]] = {}
    for name, sp in sub.choices.items():
        for action in sp._actions:
            if action.option_strings and action.help != argparse.SUPPRESS:
                out.setdefault(action.dest, {})[name] = action
    return out


def test_every_subcommand_is_built() -> None:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert set(sub.choices) == set(SUBCOMMANDS)


def test_shared_options_have_one_default_unless_an_exception_says_why() -> None:
    differ = {}
    for dest, by_cmd in _options().items():
        defaults = {cmd: a.default for cmd, a in by_cmd.items()}
        if len(by_cmd) > 1 and len({repr(v) for v in defaults.values()}) > 1:
            differ[dest] = defaults
    assert set(differ) == set(EXCEPTIONS), "a shared option's default differs without a reason"
    for dest, (expected, reason) in EXCEPTIONS.items():
        assert reason
        assert differ[dest] == expected, dest


def test_shared_options_have_one_spelling() -> None:
    options = _options()
    for dest, flag in SPELLING.items():
        for cmd, action in options.get(dest, {}).items():
            extra = [s for s in action.option_strings if s != flag]
            assert flag in action.option_strings, (cmd, dest, action.option_strings)
            assert all((cmd, s) in ALIASES for s in extra), (cmd, dest, extra)


def test_every_command_takes_quiet() -> None:
    assert set(_options()["quiet"]) == set(SUBCOMMANDS)


def test_old_no_progress_spelling_still_parses_as_quiet() -> None:
    parser = build_parser()
    for cmd in ("compare", "paper"):
        args = parser.parse_args([cmd, "--no-progress"])
        assert args.quiet is True


def test_differing_defaults_are_explained_in_help() -> None:
    """The --help of a command whose default differs says why (a parenthesis with a colon or
    'the paper', or an explicit 'default' note)."""
    options = _options()
    for dest, (expected, _) in EXCEPTIONS.items():
        for cmd in expected:
            text = options[dest][cmd].help or ""
            assert "default" in text or "(" in text, (cmd, dest, text)


def test_readme_defaults_table_matches() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme.split("## Defaults", 1)[1].split("\n## ", 1)[0]
    for dest in EXCEPTIONS:
        assert f"`--{dest.replace('_', '-')}`" in section, dest
    assert "--quiet" in section and "--jobs" in section


# -- progress ---------------------------------------------------------------------------------
class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_only_on_a_terminal_and_never_with_quiet(monkeypatch: pytest.MonkeyPatch
                                                          ) -> None:
    ns = argparse.Namespace(quiet=False)
    monkeypatch.setattr(sys, "stderr", io.StringIO())
    assert not show_progress(ns)
    monkeypatch.setattr(sys, "stderr", _Tty())
    assert show_progress(ns)
    assert not show_progress(argparse.Namespace(quiet=True))


def test_progress_bar_writes_to_stderr_only(monkeypatch: pytest.MonkeyPatch) -> None:
    err, out = _Tty(), io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    monkeypatch.setattr(sys, "stdout", out)
    with Progress(True, desc="stages", total=2) as bar:
        bar.stage("one")
        bar.stage("two")
        bar(text="x")
    assert "stages" in err.getvalue() and out.getvalue() == ""
    silent = _Tty()
    monkeypatch.setattr(sys, "stderr", silent)
    with Progress(False, desc="stages", total=2) as bar:
        bar.stage("one")
        bar(5, total=9, text="y")
    assert silent.getvalue() == ""


def test_check_json_is_untouched_by_progress_on_a_terminal(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    import json

    monkeypatch.setattr("trisearch.cli.progress._stderr_is_terminal", lambda: True)
    assert main(["check", "--builtin", "paper-fig1", "--json"]) == 0
    captured = capsys.readouterr()
    assert [r["id"] for r in json.loads(captured.out)][0] == "2.1"
    assert "check" in captured.err  # the bar was drawn, on stderr


def test_deviations_takes_situation_like_compare(tmp_path: Path) -> None:
    parser = build_parser()
    new = parser.parse_args(["deviations", "--situation", "2"])
    old = parser.parse_args(["deviations", "--situations", "2"])
    assert new.situation == old.situation == "2"
    assert defaultdict(str, vars(parser.parse_args(["verify", "--situation", "both"])))[
        "situation"] == "both"
