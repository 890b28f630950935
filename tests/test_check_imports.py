"""``trisearch check`` imports only what checking needs (issue 23: the speckle map's time).

The console script registers only the subcommand it is asked for, so ``check`` does not load
the compiled engines (numba) that ``run``, ``compare`` and ``deviations`` import; nor does it
import scipy (about 1 s of CPU time) on a speckled raster map, whose touching pixels are merged
and whose narrow chords are grouped into passages.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path


def test_check_does_not_import_the_engines() -> None:
    code = ("import io, sys, contextlib\n"
            "from trisearch.cli.main import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    status = main(['check', '--builtin', 'corridor', '--quiet'])\n"
            "print(status, 'trisearch.kernel' in sys.modules, 'numba' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["0", "False", "False"]


def test_the_full_parser_still_knows_every_command() -> None:
    from trisearch.cli.main import SUBCOMMANDS, build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    assert set(sub.choices) == set(SUBCOMMANDS)
    only = build_parser("check")
    sub = next(a for a in only._actions if a.__class__.__name__ == "_SubParsersAction")
    assert set(sub.choices) == {"check"}


def test_check_of_a_speckled_map_does_not_import_scipy(speckled_yaml: Path) -> None:
    code = ("import io, sys, contextlib\n"
            "from trisearch.cli.main import main\n"
            "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
            f"    status = main(['check', {str(speckled_yaml)!r}, '--json', '--quiet'])\n"
            "print(status, 'scipy' in sys.modules, '\"2.4\"' in out.getvalue())\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["1", "False", "True"]
