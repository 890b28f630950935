"""``trisearch paper``: the paper's whole comparison (§4.2, Figures 7-9) in one command."""

from __future__ import annotations

import argparse
import platform
import shutil
import subprocess
import time
from pathlib import Path
from typing import TYPE_CHECKING

from trisearch import __version__
from trisearch.cli.common import command_line
from trisearch.cli.options import add_engine, add_out, add_robots, add_runs
from trisearch.cli.progress import add_quiet_argument, show_progress
from trisearch.io import build_dir, default_mode, install_tree, prepare_out_dir
from trisearch.io.escape import md_code
from trisearch.maps import load_builtin
from trisearch.params import Params
from trisearch.sweep.runner import ALGORITHMS

if TYPE_CHECKING:
    from trisearch.maps.model import SearchMap
    from trisearch.sweep.sweep import SweepOutcome

__all__ = ["register", "run"]

#: The resumable store of runs, grown in place in --out (see trisearch.io.outdir).
DB = "runs.sqlite"

DESCRIPTION = """\
Reproduce §4.2 of the paper on the built-in reconstruction of Figure 1 (paper-fig1): all eight
algorithms (S3, S2, S1, LFP, RU, LF, RW, R) in situation I, and S2 and S3 in situation II, for
1-13 robots and --runs runs per point (the paper: at least 100), with the default parameters.
Runs go into one SQLite database (resumable: stop it and run it again), then figures, the
ranking per robot count and the verdicts on the paper's claims are written to --out, with the
wall time this command took.
"""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("paper", help="reproduce the paper's comparison (Figs. 7-9) on paper-fig1",
                       description=DESCRIPTION,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_runs(p, default=100, help="runs per point (100)")
    add_robots(p, default="1-13", many=True, command="paper",
               help="robot counts (1-13, the paper's §4.2)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (1)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler instead")
    add_out(p, default=Path("reports/paper"),
            help="output directory (default reports/paper, the committed report; created, "
            "with its parents); a directory holding files trisearch paper did not write is "
            "refused; its CHANGES.md, if any, is copied into README.md as the \"what changed\" "
            "section",
            force_help="write into an --out holding other files: only paper's own files "
            "are replaced, nothing else is touched")
    add_quiet_argument(p, old_spelling=True)
    add_engine(p, default="kernel",
               help="kernel (default: compiled, fast) or reference (the explicit engine); "
               "both give the same runs (the differential property)")
    p.set_defaults(func=run)


def _git_commit() -> str:
    try:
        out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, timeout=5, check=False)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def run(args: argparse.Namespace) -> int:
    from trisearch.sweep.analysis import paper_verdicts
    from trisearch.sweep.sweep import run_sweep

    robots = list(args.robots)
    search_map = load_builtin("paper-fig1")
    params = Params()
    prepare_out_dir(args.out, flag="--out", force=args.force, in_place=(DB,))
    args.out.mkdir(mode=default_mode(directory=True), exist_ok=True)
    db = args.out / DB
    t0 = time.perf_counter()
    common = dict(robots=robots, runs=args.runs, db=db, jobs=args.jobs,
                  scheduler=args.scheduler, progress=show_progress(args),
                  engine=args.engine)
    first = run_sweep(search_map, params, algorithms=list(ALGORITHMS), situations=[1],
                      desc="situation I", **common)
    second = run_sweep(search_map, params, algorithms=["s3", "s2"], situations=[2],
                       desc="situation II", **common)
    wall = time.perf_counter() - t0
    rows = first.rows + second.rows
    ran = first.ran + second.ran
    with build_dir(args.out) as tmp:
        _write(args, tmp, rows=rows, first=first, second=second, wall=wall, db=db,
               search_map=search_map, params=params)
        install_tree(tmp, args.out, flag="--out", force=args.force, in_place=(DB,))
    for v in paper_verdicts(rows):
        print(f"{v.verdict:>16}  {v.claim} ({v.metric}): {v.detail}")
    print(f"{ran} runs in {wall:.1f} s; written to {args.out}")
    return 0


def _write(args: argparse.Namespace, tmp: Path, *, rows: list, first: SweepOutcome,
           second: SweepOutcome, wall: float, db: Path, search_map: SearchMap,
           params: Params) -> None:
    """Every output file of ``paper`` into ``tmp`` (installed into --out afterwards)."""
    from trisearch.sweep.analysis import cells, paper_verdicts
    from trisearch.sweep.outputs import write_outputs

    table = cells(rows)
    verdicts = paper_verdicts(rows)
    ran = first.ran + second.ran
    note, kept = tmp / "TIMING.md", args.out / "TIMING.md"
    if ran == 0 and kept.is_file() and not kept.is_symlink():
        print(f"every run was already in {db}; {kept} (the timing of the call that ran them) "
              f"is kept")
        shutil.copyfile(kept, note)
    else:
        note.write_text(
            f"# How this reproduction was made\n\n"
            f"- command: {md_code(command_line(args), table=False)}\n"
            f"- trisearch {__version__}, git commit {_git_commit()}\n"
            f"- machine: {platform.machine()}, {platform.processor() or 'cpu'}, Python "
            f"{platform.python_version()}, {args.jobs} job(s)\n"
            f"- runs: {first.planned + second.planned} planned, {ran} run by this call, "
            f"{first.planned + second.planned - ran} already in "
            f"{md_code(db.name, table=False)}\n"
            f"- wall time of this call: {wall:.1f} s ({wall / 60:.1f} min)\n")

    timing = "\n".join(ln for ln in note.read_text().splitlines() if ln.startswith("- "))
    from trisearch.plotting.compare import comparison_figures

    figures = comparison_figures(tmp, table, map_name=search_map.name)
    write_outputs(tmp, rows, table, verdicts, search_map=search_map, params=params,
                  figures=figures,
                  command=command_line(args), wall_time=wall, ran=ran, jobs=args.jobs,
                  timing_note="The runs were made by this call (from `TIMING.md`):\n\n"
                  + timing)
    _append_changes(args.out / CHANGES, tmp / "README.md")


#: The hand-written "what changed" section kept in --out: a source paper reads, never writes.
CHANGES = "CHANGES.md"


def _append_changes(source: Path, readme: Path) -> None:
    """Re-emit ``source`` (the section on what changed against the previous committed
    version, written by hand) at the end of the generated README, so that regenerating the
    report keeps it; a link or a non-file there is refused, like every input."""
    if not source.exists() and not source.is_symlink():
        return
    from trisearch.io import read_text

    text = read_text(source, what="the what-changed section").strip()
    if text:
        with open(readme, "a", encoding="utf-8") as fh:
            fh.write("\n" + text + "\n")
