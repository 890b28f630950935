"""README's "Test your own map" section works as written (issue 25).

Fast: its robot file is the TurtleBot3 parameters of examples/tb3_burger.toml, its API example
compiles and names what the package has, ``init-tests`` writes the example test file from the
package data (the same file as examples/test_my_map.py), and ``--trisearch-config`` reaches
``runs_on(map)``.  Slow: from a wheel installed under a prefix, in a directory outside the
checkout, the section's commands and its API example run as written.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from trisearch.cli.init_tests import template_text
from trisearch.cli.main import main
from trisearch.io import loads_toml

ROOT = Path(__file__).resolve().parent.parent


def block(name: str) -> str:
    """The code block between ``<!-- NAME -->`` and ``<!-- /NAME -->`` in README.md."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    found = re.search(rf"<!-- {name} -->\s*```[a-z]*\n(.*?)```\s*<!-- /{name} -->", text, re.S)
    assert found, name
    return found.group(1)


def test_the_robot_file_is_the_turtlebot3_config() -> None:
    shown = loads_toml(block("own-map-robot"), source="README")["params"]
    kept = loads_toml((ROOT / "examples" / "tb3_burger.toml").read_text(), source="tb3")
    assert shown == kept["params"]


def test_the_api_example_compiles_and_names_the_public_api() -> None:
    code = block("own-map-api")
    compile(code, "README", "exec")
    for name in ("runs_on", "run_case", "check_case", "case_metrics"):
        assert f"import {name}" in code or f", {name}" in code, name


def test_init_tests_writes_the_example_from_the_package(tmp_path: Path, capsys) -> None:
    assert (ROOT / "examples" / "test_my_map.py").read_text() == template_text()
    assert main(["init-tests", str(tmp_path / "a" / "tests")]) == 0
    written = tmp_path / "a" / "tests" / "test_my_map.py"
    assert written.read_text() == template_text()
    written.write_text("# mine\n")
    assert main(["init-tests", str(tmp_path / "a" / "tests")]) == 2
    assert "refusing to replace" in capsys.readouterr().err
    assert written.read_text() == "# mine\n"


def test_the_plugin_config_reaches_runs_on_a_map(tmp_path: Path) -> None:
    """The bug of the issue: ``runs_on(trisearch_map)`` ignored --trisearch-config (a = 1 m
    on a TurtleBot3 map); under the plugin it draws cases with the file's parameters, and
    the session fixtures use the same ones."""
    (tmp_path / "test_cfg.py").write_text(
        "from hypothesis import given, settings\n"
        "from trisearch.strategies import runs_on, default_params\n"
        "def test_cfg(trisearch_map, trisearch_params):\n"
        "    assert trisearch_params.a == default_params().a == 0.35\n"
        "    @settings(max_examples=2, database=None, deadline=None)\n"
        "    @given(runs_on(trisearch_map, robots=1, algorithms='s3', situations=2))\n"
        "    def inner(case):\n"
        "        assert case.params.a == 0.35\n"
        "    inner()\n")
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                          "-p", "no:xdist", str(tmp_path / "test_cfg.py"),
                          "--trisearch-map", "builtin:tb3-sandbox", "--trisearch-config",
                          str(ROOT / "examples" / "tb3_burger.toml")],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]


@pytest.mark.slow
def test_the_section_works_from_a_non_editable_install(
        tmp_path: Path, installed_wheel: tuple[Path, Path]) -> None:
    """The Done-when: a wheel installed under a prefix (no checkout on the path), in a
    directory outside the checkout, with the README's TurtleBot3 file: every command of the
    section and its API example run as written."""
    prefix, site = installed_wheel
    env = {**os.environ, "PYTHONPATH": str(site),
           "PATH": f"{prefix / 'bin'}{os.pathsep}{Path(sys.executable).parent}{os.pathsep}"
                   f"{os.environ.get('PATH', '')}"}
    work = tmp_path / "elsewhere"
    work.mkdir()
    (work / "my_robot.toml").write_text(block("own-map-robot"))
    where = subprocess.run([sys.executable, "-c", "import trisearch; print(trisearch.__file__)"],
                           cwd=work, env=env, capture_output=True, text=True, check=True)
    assert where.stdout.startswith(str(site)), where.stdout
    for line in block("own-map-commands").splitlines():
        if line.strip():
            run = subprocess.run(shlex.split(line) + (["-p", "no:cacheprovider"]
                                                      if line.startswith("pytest") else []),
                                 cwd=work, env=env, capture_output=True, text=True, timeout=900)
            assert run.returncode == 0, (line, run.stdout[-3000:], run.stderr[-3000:])
    assert (work / "my_tests" / "test_my_map.py").is_file()
    (work / "test_tb3.py").write_text(block("own-map-api"))
    run = subprocess.run(["pytest", "-q", "-p", "no:cacheprovider", "test_tb3.py"], cwd=work,
                         env=env, capture_output=True, text=True, timeout=900)
    assert run.returncode == 0 and "1 passed" in run.stdout, run.stdout[-3000:]
