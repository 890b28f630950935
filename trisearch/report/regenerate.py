"""Regenerate the committed reports in ``reports/`` with one command.

Run from anywhere inside a checkout (it works in the checkout's root)::

    python -m trisearch.report.regenerate                 # both reports
    python -m trisearch.report.regenerate --only tb3-sandbox

Each report is exactly the ``trisearch report`` command listed in :data:`REPORTS` (shown on
the page as the command that produced every figure), run as that command in a child process
(``python -m trisearch.cli.main report ...``): this module imports nothing from the CLI, so
the arrows between the rooms keep pointing down (ARCHITECTURE.md).  To include the property
results, write the verification record first:
``trisearch verify --json-out reports/verification.json`` (the report reads it from there).
"""

from __future__ import annotations

import argparse
import shlex
import subprocess
import sys
import time
from pathlib import Path

from trisearch.errors import InputError

__all__ = ["REPORTS", "main"]

#: name -> the arguments of ``trisearch report`` (paths relative to the checkout root).
#: ``--force``: the committed directories may hold files written before trisearch kept its
#: ledger of them (``.trisearch-files``); only the report's own files are replaced.
REPORTS: dict[str, list[str]] = {
    "paper-fig1": ["--builtin", "paper-fig1", "--out", "reports/paper-fig1", "--force",
                   "--robots", "1,3,13", "--algorithms", "s1,s2,s3", "--runs", "20",
                   "--verification", "reports/verification.json"],
    "tb3-sandbox": ["--builtin", "tb3-sandbox", "--config", "examples/tb3_burger.toml",
                    "--out", "reports/tb3-sandbox", "--force", "--robots", "1,3",
                    "--algorithms", "s1,s2,s3", "--runs", "20",
                    "--verification", "reports/verification.json"],
}


def _checkout_root() -> Path:
    root = Path(__file__).resolve().parents[2]
    if not ((root / "pyproject.toml").is_file() and (root / "spec").is_dir()):
        raise InputError(f"{root} is not a trisearch checkout (no pyproject.toml and spec/); "
                         f"the committed reports live in a checkout")
    return root


def main(argv: list[str] | None = None) -> int:
    """Write ``reports/<name>/`` for every report (or the ``--only`` ones)."""
    ap = argparse.ArgumentParser(prog="python -m trisearch.report.regenerate",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", action="append", choices=sorted(REPORTS), metavar="NAME",
                    help=f"regenerate only this report ({', '.join(REPORTS)}); repeatable")
    ap.add_argument("--quiet", action="store_true", help="no progress bars")
    ns = ap.parse_args(argv)
    try:
        root = _checkout_root()
    except InputError as exc:
        print(f"regenerate: error: {exc}", file=sys.stderr)
        return 2
    for name in ns.only or list(REPORTS):
        words = ["report", *REPORTS[name]]
        print(f"+ trisearch {' '.join(shlex.quote(w) for w in words)}", file=sys.stderr)
        t0 = time.perf_counter()
        # --quiet: the progress bars (stderr) are held back, and shown only on failure, so
        # that the command on the page stays exactly the one in REPORTS
        proc = subprocess.run([sys.executable, "-m", "trisearch.cli.main", *words], cwd=root,
                              check=False, stderr=subprocess.PIPE if ns.quiet else None,
                              text=True)
        if proc.returncode != 0:
            if ns.quiet:
                print(proc.stderr[-4000:], file=sys.stderr)
            print(f"regenerate: {name}: the command exited with {proc.returncode}",
                  file=sys.stderr)
            return proc.returncode
        print(f"  {name}: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
