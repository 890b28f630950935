"""One spelling, one default and one parser per shared option across every subcommand
(issues 14 and 25).

Every subparser is built and its options read back.  An option two commands share has the
same default and the same flag spelling in both, unless it is in EXCEPTIONS below, each with
the reason its --help gives (the README's "Defaults" section is the same table).  Then every
shared option is parsed on every command that has it (trisearch/cli/options.py): lists and
ranges where several values make sense, one refusal naming the command to use where not.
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
                "report": "1,3", "deviations": "3,7,13", "smc": 3},
               "each command's workload: one run of the Figure 6 team; a chain exponential in "
               "robots; small counterexamples; the paper's range; a quick page; three points"),
    "situation": ({"run": 1, "markov": 1, "compare": "1", "report": 2, "verify": "1,2",
                   "deviations": "1,2", "smc": 1},
                  "report covers maps without targets; verify and deviations judge both rules"),
    "engine": ({"run": "auto", "verify": None, "compare": None, "paper": "kernel",
                "deviations": "kernel", "smc": "kernel"},
               "run picks by the map's size (the reference on small maps, where it is faster "
               "than the kernel's start); sweeps need "
               "the compiled one; verify follows $TRISEARCH_ENGINE; compare's None is kernel, "
               "faults included"),
    "algorithms": ({"compare": "all", "verify": "s1,s2,s3", "report": "s1,s2,s3"},
                   "compare draws the paper's Figures 7-9 with the baselines"),
    "runs": ({"compare": 100, "paper": 100, "deviations": 100, "verify": 50, "report": 5,
              "markov": 200, "smc": None},
             "each command's workload: the paper's 100 runs per point; 50 examples; a page in "
             "minutes; the ECDF beside an exact CDF; smc's --runs fixes an estimate's size "
             "(without it --half-width sets it)"),
    "out": ({"verify": Path("verify-out"), "compare": None, "report": None,
             "paper": Path("reports/paper"), "deviations": Path("reports/paper/deviations"),
             "smc": Path("smc-out")},
            "paper and deviations regenerate the committed reports; report needs --out; smc "
            "writes there only a counterexample"),
    "db": ({"compare": Path("compare.sqlite"), "smc": None},
           "smc keeps its runs in a temporary store unless --db is given"),
    "property": ({"markov": [], "smc": None},
                 "markov checks any number of properties; smc decides exactly one"),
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

#: The old names of --runs, hidden, still parsed.
OLD_RUNS = {"verify": "--examples", "report": "--seeds", "markov": "--mc-runs"}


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
    assert new.situation == old.situation == (2,)
    assert defaultdict(str, vars(parser.parse_args(["verify", "--situation", "both"])))[
        "situation"] == (1, 2)


# -- every shared option on every command (issue 25) ------------------------------------------
def _need(cmd: str) -> list[str]:
    """What a command needs besides the option tested (report's --out)."""
    if cmd == "smc":
        return ["--property", 'P>=0.9 [F<=600 "done"]']
    return ["--out", "r"] if cmd == "report" else []


def _parsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


def _usage_error(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "see trisearch" in err and "--help" in err, err
    return err


#: Commands taking several robot counts / situations, and the one-value ones.
MANY_ROBOTS = ("verify", "compare", "paper", "report", "deviations")
ONE_ROBOT = ("run", "markov", "smc")
MANY_SITUATIONS = ("verify", "compare", "deviations")
ONE_SITUATION = ("run", "markov", "report", "smc")
MAP_COMMANDS = ("check", "run", "verify", "markov", "compare", "report", "deviations")


def test_the_robots_and_situation_options_are_where_the_table_says() -> None:
    options = _options()
    assert set(options["robots"]) == set(MANY_ROBOTS + ONE_ROBOT)
    assert set(options["situation"]) == set(MANY_SITUATIONS + ONE_SITUATION)


@pytest.mark.parametrize("cmd", MANY_ROBOTS)
def test_robots_take_a_count_a_range_and_a_list(cmd: str) -> None:
    parser = build_parser()
    for text, want in (("3", (3,)), ("1-3", (1, 2, 3)), ("1,3", (1, 3)), ("1,3-4", (1, 3, 4))):
        assert parser.parse_args([cmd, *_need(cmd), "--robots", text]).robots == want


@pytest.mark.parametrize("cmd", ONE_ROBOT)
def test_one_robot_count_where_one_run_is_made(cmd: str, capsys: pytest.CaptureFixture[str]
                                               ) -> None:
    assert build_parser().parse_args([cmd, *_need(cmd), "--robots", "4"]).robots == 4
    for text in ("1-3", "1,3"):
        err = _usage_error([cmd, *_need(cmd), "--builtin", "paper-fig1", "--robots", text],
                           capsys)
        assert f"{cmd} takes one robot count" in err and "use compare for several" in err


@pytest.mark.parametrize("cmd", MANY_ROBOTS + ONE_ROBOT)
@pytest.mark.parametrize("bad", ["0", "x", "3-1", "1-"])
def test_a_bad_robot_count_is_one_line_naming_the_option(cmd: str, bad: str,
                                                          capsys: pytest.CaptureFixture[str]
                                                          ) -> None:
    assert "argument --robots" in _usage_error([cmd, "--robots", bad], capsys)


@pytest.mark.parametrize("cmd", MANY_SITUATIONS)
def test_situations_take_one_or_both(cmd: str) -> None:
    parser = build_parser()
    for text, want in (("1", (1,)), ("2", (2,)), ("1,2", (1, 2)), ("both", (1, 2))):
        assert parser.parse_args([cmd, "--situation", text]).situation == want


@pytest.mark.parametrize("cmd", ONE_SITUATION)
def test_one_situation_where_one_stop_rule_is_run(cmd: str, capsys: pytest.CaptureFixture[str]
                                                  ) -> None:
    assert build_parser().parse_args([cmd, *_need(cmd), "--situation", "2"]).situation == 2
    err = _usage_error([cmd, "--situation", "1,2"], capsys)
    assert f"{cmd} takes one situation" in err


@pytest.mark.parametrize("cmd", MAP_COMMANDS)
def test_every_command_that_takes_a_map_takes_start_and_target(cmd: str) -> None:
    args = build_parser().parse_args([cmd, *_need(cmd), "--start=-6.3,-9.5", "--start", "1,2",
                                      "--target", "3,4"])
    assert args.start == [(-6.3, -9.5), (1.0, 2.0)] and args.target == [(3.0, 4.0)]


@pytest.mark.parametrize("cmd", MAP_COMMANDS)
def test_a_negative_start_without_equals_gets_the_fix(cmd: str,
                                                       capsys: pytest.CaptureFixture[str]
                                                       ) -> None:
    err = _usage_error([cmd, "--start", "-6.3,-9.5"], capsys)
    assert "--start=-6.3,-9.5" in err


def test_no_option_is_abbreviated(capsys: pytest.CaptureFixture[str]) -> None:
    for name, parser in _parsers().items():
        assert parser.allow_abbrev is False, name
    err = _usage_error(["verify", "--builtin", "paper-fig1", "--start", "0.5,0.5", "--exa",
                        "3"], capsys)
    assert "--exa" in err


def test_an_unknown_option_names_the_one_meant(capsys: pytest.CaptureFixture[str]) -> None:
    err = _usage_error(["run", "--builtin", "paper-fig1", "--robts", "3"], capsys)
    assert "did you mean --robots?" in err and err.startswith("trisearch run: error:")


@pytest.mark.parametrize("cmd", sorted(_options()["runs"]))
def test_runs_is_the_count_of_seeded_runs_everywhere(cmd: str,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    parser = build_parser()
    assert parser.parse_args([cmd, *_need(cmd), "--runs", "7"]).runs == 7
    if cmd in OLD_RUNS:
        assert parser.parse_args([cmd, *_need(cmd), OLD_RUNS[cmd], "7"]).runs == 7
        assert OLD_RUNS[cmd] not in _parsers()[cmd].format_usage()  # hidden
    assert "argument --runs" in _usage_error([cmd, "--runs", "0"], capsys)


@pytest.mark.parametrize("cmd", sorted(_options()["seed"]))
def test_a_negative_seed_is_refused_by_the_parser(cmd: str,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    assert build_parser().parse_args([cmd, "--seed", "5"]).seed == 5
    assert "argument --seed: must be >= 0" in _usage_error([cmd, "--seed", "-1"], capsys)


def test_algorithm_and_algorithms_both_work_everywhere() -> None:
    parser = build_parser()
    for cmd in ("run", "markov"):
        assert parser.parse_args([cmd, "--algorithms", "s2"]).algorithm == "s2"
    for cmd in ("verify", "compare", "report"):
        assert parser.parse_args([cmd, *_need(cmd), "--algorithm", "s2"]).algorithms == ("s2",)
        assert parser.parse_args([cmd, *_need(cmd), "--algorithms", "S3, s1"]
                                 ).algorithms == ("s3", "s1")


def test_every_engine_option_offers_the_same_engines() -> None:
    from trisearch.cli.options import ENGINES

    # the same two engines everywhere; ``auto`` (chosen by the map's size) where it is the
    # default, in ``run``
    for cmd, action in _options()["engine"].items():
        expected = ("auto", *ENGINES) if cmd == "run" else ENGINES
        assert tuple(action.choices) == expected, cmd


def test_every_json_and_out_option_is_the_shared_one() -> None:
    options = _options()
    assert set(options["json"]) >= {"check", "run", "verify", "markov", "compare", "params",
                                    "deviations"}
    assert set(options["out"]) == {"verify", "compare", "paper", "report", "deviations", "smc"}
    for cmd, action in options["out"].items():
        assert "created" in action.help, cmd  # and its parents: prepare_out_dir makes them


def test_out_creates_its_parents(tmp_path: Path) -> None:
    from trisearch.io import prepare_out_dir

    out = prepare_out_dir(tmp_path / "a" / "b" / "c", flag="--out")
    assert out.parent.is_dir() and not out.exists()
