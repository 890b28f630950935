"""Build a report: check the map, run the searches, measure coverage, gather the verification.

:func:`build_report` writes, into ``out``:

* ``index.html`` — one self-contained page (pictures as ``data:`` URIs, inline CSS, no script);
* ``report.md`` — its Markdown twin, with the pictures in ``images/`` beside it;
* ``report.json`` — the numbers of the page (coverage, statistics, exact results, options).

Everything is built in a temporary directory beside ``out`` and moved into place at the end,
so an error leaves nothing half-written (and an earlier report in ``out`` untouched).
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tqdm import tqdm

import trisearch
from trisearch.accessibility import DEFAULT_MAX_VERTICES, accessibility
from trisearch.algorithm import World, simulate
from trisearch.errors import InputError
from trisearch.io.outdir import install_tree, prepare_out_dir
from trisearch.maps.model import SearchMap
from trisearch.params import Params
from trisearch.report import correctness, figures
from trisearch.report.coverage import DiscCache, coverage_curve
from trisearch.report.guarantees import compute_guarantees
from trisearch.report.page import render_html, render_markdown
from trisearch.report.sections import SECTIONS, THRESHOLDS, Context, page_blocks, summary_json

__all__ = ["MANIFEST", "ReportOptions", "build_report", "SECTIONS"]

#: The file that marks a directory as a trisearch report (so it may be replaced).
MANIFEST = "report.json"

ALGORITHMS = ("s1", "s2", "s3")


@dataclass
class ReportOptions:
    """What to run and where things are.  ``command`` is the exact command line shown on the
    page; ``map_args`` / ``param_args`` are the map and parameter arguments in that command
    (used to write the equivalent ``trisearch run`` / ``check`` commands)."""

    robots: tuple[int, ...] = (1, 3)
    algorithms: tuple[str, ...] = ALGORITHMS
    seeds: int = 5
    situation: int = 2
    moments: tuple[float, ...] = (0.1, 0.25, 0.5)
    checkpoints: int = 60
    verification: Path | None = None
    spec_dir: Path | None = None
    markov_max_states: int = 20_000
    markov_max_seconds: float = 3.0
    max_vertices: int = DEFAULT_MAX_VERTICES
    max_loops: int | None = None
    verify_examples: int = 10  # a bounded `verify MAP` when no verification record is given
    verify_robots: tuple[int, int] | None = None  # default: 1 .. max(robots), at most 4
    verify_seed: int = 0
    progress: bool = True
    command: str = ""
    map_args: Sequence[str] = ()
    param_args: Sequence[str] = ()
    repo_root: Path = field(default_factory=Path.cwd)

    def validate(self) -> None:
        """Raise :class:`InputError` naming the first bad option."""
        if not self.robots or any(isinstance(m, bool) or m < 1 for m in self.robots):
            raise InputError(f"--robots: need positive robot counts, got {self.robots!r}")
        bad = [a for a in self.algorithms if a not in ALGORITHMS]
        if not self.algorithms or bad:
            raise InputError(f"--algorithms: choose from {', '.join(ALGORITHMS)}, got "
                             f"{','.join(self.algorithms) or 'nothing'}")
        if self.seeds < 1:
            raise InputError(f"--seeds must be >= 1, got {self.seeds}")
        if self.situation not in (1, 2):
            raise InputError(f"--situation must be 1 or 2, got {self.situation}")
        if any(not (0 < m < 1) for m in self.moments):
            raise InputError(f"--moments: fractions strictly between 0 and 1, got "
                             f"{self.moments!r}")
        if self.checkpoints < 1:
            raise InputError(f"--checkpoints must be >= 1, got {self.checkpoints}")
        if self.markov_max_states < 1:
            raise InputError(f"--markov-max-states must be >= 1, got {self.markov_max_states}")
        if not (math.isfinite(self.markov_max_seconds) and self.markov_max_seconds > 0):
            raise InputError(f"--markov-max-seconds must be a positive number, got "
                             f"{self.markov_max_seconds}")
        if self.max_vertices < 1:
            raise InputError(f"--max-vertices must be >= 1, got {self.max_vertices}")
        if self.max_loops is not None and self.max_loops < 1:
            raise InputError(f"--max-loops must be >= 1, got {self.max_loops}")
        if isinstance(self.verify_examples, bool) or self.verify_examples < 0:
            raise InputError(f"--verify-examples must be >= 0, got {self.verify_examples}")
        if self.verify_seed < 0:
            raise InputError(f"--verify-seed must be >= 0, got {self.verify_seed}")


# -- helpers -----------------------------------------------------------------------------------
def _git_version(root: Path) -> str:
    """``<commit>`` (with ``+dirty`` if the code has changes) or ``""`` outside a checkout.

    Changes under ``reports/`` (the regenerated reports themselves) do not make it dirty."""
    try:
        sha = subprocess.run(["git", "-C", str(root), "rev-parse", "--short=12", "HEAD"],
                             capture_output=True, text=True, timeout=10, check=True).stdout
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain",
                                "--untracked-files=no", "--", ".", ":(exclude)reports"],
                               capture_output=True, text=True, timeout=10, check=True).stdout
    except (OSError, subprocess.SubprocessError):
        return ""
    return sha.strip() + ("+dirty" if dirty.strip() else "")


#: What a report writes into its directory (a directory name ends in ``/``): a foreign
#: file there is refused before any work, even with ``--force`` (it could not be replaced).
REPORT_FILES = ("index.html", "report.md", MANIFEST, "images/", "players/", "verify/")


def _prepare_out(out: Path, force: bool = False) -> None:
    """Refuse, before any work, an ``--out`` that holds files trisearch did not write
    (unless ``force``; a foreign one among :data:`REPORT_FILES` always), is not a
    directory, or cannot be written (:mod:`trisearch.io.outdir`)."""
    prepare_out_dir(out, flag="--out", force=force, reserved=REPORT_FILES)


def _install(tmp: Path, out: Path, force: bool = False) -> None:
    """Move the finished build ``tmp`` into ``out`` file by file: only files this report
    writes (or an earlier report wrote, unchanged) are replaced; nothing else is touched."""
    install_tree(tmp, out, flag="--out", force=force)


def _publish_modes(root: Path) -> None:
    """Ordinary permissions (mkdtemp/mkstemp make private ones): 0777/0666 less the umask."""
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(root, 0o777 & ~mask)
    for p in root.rglob("*"):
        os.chmod(p, (0o777 if p.is_dir() else 0o666) & ~mask)


def _json_default(o: Any) -> Any:
    if isinstance(o, Path):
        return str(o)
    if isinstance(o, tuple):
        return list(o)
    if hasattr(o, "tolist"):
        return o.tolist()
    return str(o)


def _clean(o: Any) -> Any:
    """JSON-safe copy (inf/nan → strings, tuple keys → strings)."""
    if isinstance(o, dict):
        return {(",".join(map(str, k)) if isinstance(k, tuple) else str(k)): _clean(v)
                for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_clean(v) for v in o]
    if isinstance(o, float) and not math.isfinite(o):
        return "inf" if o > 0 else "-inf" if o < 0 else "nan"
    if hasattr(o, "tolist"):
        return _clean(o.tolist())
    return o


# -- the report ----------------------------------------------------------------------------------
def build_report(search_map: SearchMap, params: Params, out: str | Path,
                 options: ReportOptions | None = None, *, force: bool = False
                 ) -> dict[str, Any]:
    """Write the report on ``search_map`` into ``out``; return its summary (report.json).

    Raises :class:`InputError` for bad options, a bad verification file or an unusable
    output directory, before anything is written.
    """
    opts = options or ReportOptions()
    opts.validate()
    out = Path(out)
    _prepare_out(out, force)
    t_start = time.perf_counter()
    verification_path = opts.verification
    verification = None
    if verification_path is not None:
        if not verification_path.is_file():
            raise InputError(f"--verification {verification_path}: no such file")
        verification = correctness.load_verification(verification_path)
    spec_dir = opts.spec_dir
    spec_items = correctness.load_spec(spec_dir) if spec_dir and spec_dir.is_dir() else None

    from trisearch.assumptions import check_all

    acc = accessibility(search_map, params, max_vertices=opts.max_vertices)
    results = check_all(search_map, params, acc=acc)
    world = None
    world_error = ""
    try:
        world = World.build(search_map, params, robots=max(opts.robots), acc=acc)
    except InputError as exc:
        world_error = str(exc)
    if world is not None and not world.starts_generated and max(opts.robots) > len(world.starts):
        raise InputError(f"--robots {max(opts.robots)}: the map has only {len(world.starts)} "
                         f"start place(s)")

    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent
                                if str(out.parent) else "."))
    try:
        if verification is None and opts.verify_examples and acc.V_a:
            # the map's starts when the runs can use them, else drawn admissible ones
            verification = _verify_map(tmp, out, search_map, params, opts,
                                       starts="auto" if world is not None else "random")
            verification_path = out / VERIFY_JSON
        summary = _build(tmp, search_map, params, opts, acc, results, world, world_error,
                         verification, verification_path, spec_items, spec_dir, out, t_start)
        _publish_modes(tmp)
        _install(tmp, out, force)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return summary


#: Where the report keeps its own `verify MAP --json` document (counterexamples beside it).
VERIFY_DIR = "verify"
VERIFY_JSON = f"{VERIFY_DIR}/verify.json"


def _verify_map(tmp: Path, out: Path, search_map: SearchMap, params: Params,
                opts: ReportOptions, *, starts: str = "auto") -> dict[str, Any]:
    """A bounded ``verify MAP`` of this map (``opts.verify_examples`` examples, both
    situations, the report's algorithms and robot counts up to 4), written to
    ``verify/verify.json`` with any counterexample under ``verify/counterexamples/``; returns
    its record (:func:`~trisearch.report.correctness.record_from_verify`)."""
    from trisearch.strategies import MapSpace
    from trisearch.verify.onmap import verify_into

    lo, hi = opts.verify_robots or (1, min(4, max(opts.robots)))
    if opts.progress:
        print(f"report: verify MAP, {opts.verify_examples} example(s) ...", file=sys.stderr)
    t0 = time.perf_counter()
    space = MapSpace.of(search_map, params, max_vertices=opts.max_vertices)
    target = tmp / VERIFY_DIR
    target.mkdir()
    found = verify_into(target, out / VERIFY_DIR, space, robots=(lo, hi),
                         algorithms=opts.algorithms, situations=(1, 2),
                         starts=starts, targets="auto", examples=opts.verify_examples,
                         seed=opts.verify_seed, engine="reference", progress=None,
                         write_worst=False, faults=None, drawn_failure=None,
                         max_loops=opts.max_loops)
    seconds = time.perf_counter() - t0
    doc = found.to_dict()
    command = " ".join(["trisearch verify", *opts.map_args, *opts.param_args, "--robots",
                        f"{lo}-{hi}", "--algorithms", ",".join(opts.algorithms),
                        "--examples", str(opts.verify_examples), "--seed",
                        str(opts.verify_seed), "--starts", starts]
                       + (["--max-loops", str(opts.max_loops)] if opts.max_loops else []))
    doc.update(command=command, code_version=trisearch.__version__,
               started=_dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"))
    (target / "verify.json").write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n",
                                        encoding="utf-8")
    return correctness.record_from_verify(doc, source=str(out / VERIFY_JSON),
                                          command=command, seconds=round(seconds, 3))


def _build(tmp: Path, search_map: SearchMap, params: Params, opts: ReportOptions, acc: Any,
           results: list[Any], world: World | None, world_error: str,
           verification: dict[str, Any] | None, verification_path: Path | None,
           spec_items: list[dict[str, Any]] | None, spec_dir: Path | None, out: Path,
           t_start: float) -> dict[str, Any]:
    """Compute, draw and write everything into ``tmp``; return report.json's content."""
    ctx = Context(search_map, params, opts, acc, results, world, world_error, verification,
                  verification_path, spec_items, spec_dir, out, t_start)
    images = tmp / "images"
    images.mkdir()
    _map_figure(ctx, images)
    if world is not None:
        _searches(ctx)
        _coverage_figures(ctx, images)
        ctx.guarantees = compute_guarantees(ctx)
    _statistics(ctx, images)
    _players(ctx, tmp)
    if verification:
        figures.properties_figure(verification, images / "properties.png")
    ctx.version = trisearch.__version__
    ctx.git = _git_version(opts.repo_root)
    ctx.generated = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    title, blocks = page_blocks(ctx)
    (tmp / "index.html").write_text(render_html(blocks, title=title, root=tmp),
                                    encoding="utf-8")
    (tmp / "report.md").write_text(render_markdown(blocks), encoding="utf-8")
    summary = summary_json(ctx)
    (tmp / MANIFEST).write_text(json.dumps(_clean(summary), indent=1, default=_json_default,
                                           allow_nan=False) + "\n", encoding="utf-8")
    return summary


def _map_figure(ctx: Context, images: Path) -> None:
    """map.png, with the starts the runs use when the map has none."""
    drawn, world = ctx.search_map, ctx.world
    if world is not None and world.starts_generated:
        drawn = dataclasses.replace(drawn, starts=tuple(world.xy[v] for v in world.starts))
    figures.map_figure(drawn, ctx.acc, ctx.results, images / "map.png")


def _searches(ctx: Context) -> None:
    """Every run (algorithm x robots x seed) and its exact coverage curve."""
    opts = ctx.opts
    bar = dict(file=sys.stderr, disable=not opts.progress, leave=False, dynamic_ncols=True)
    cache = DiscCache(ctx.search_map, ctx.params, ctx.acc.grid)
    with tqdm(total=len(ctx.configs) * opts.seeds, desc="report: runs + coverage",
              unit="run", **bar) as pbar:
        for alg, m in ctx.configs:
            for seed in range(opts.seeds):
                pbar.set_postfix_str(f"{alg} m={m} seed={seed}")
                r = simulate(None, algorithm=alg, robots=m, situation=opts.situation,
                             seed=seed, max_loops=opts.max_loops, world=ctx.world)
                c = coverage_curve(r, cache, checkpoints=opts.checkpoints,
                                   moments=opts.moments if seed == 0 else (),
                                   thresholds=THRESHOLDS)
                if seed != 0:
                    c.snapshots.clear()  # only the first seed's regions are drawn
                ctx.runs.setdefault((alg, m), []).append(r)
                ctx.curves.setdefault((alg, m), []).append(c)
                pbar.update()


def _coverage_figures(ctx: Context, images: Path) -> None:
    opts = ctx.opts
    for m in opts.robots:
        figures.coverage_figure([c for alg in opts.algorithms for c in ctx.curves[(alg, m)]],
                                images / f"coverage-{m}.png", robots=m,
                                situation=opts.situation, map_name=ctx.search_map.name)
        figures.uncovered_figure(
            ctx.search_map, ctx.acc, [(ctx.runs[(alg, m)][0], ctx.curves[(alg, m)][0])
                                      for alg in opts.algorithms],
            images / f"uncovered-{m}.png", robots=m)


def _statistics(ctx: Context, images: Path) -> None:
    """Monte Carlo statistics, the exact chains where small enough, search-time.png."""
    opts = ctx.opts
    ctx.stats = {k: correctness.run_statistics(v, [c.final for c in ctx.curves[k]])
                 for k, v in ctx.runs.items()}
    if ctx.world is None:
        ctx.exact = {"available": False, "why": "no search could run on this map",
                     "storm": "", "results": {}}
        return
    if opts.progress:
        print("report: exact Markov chains (where small enough) ...", file=sys.stderr)
    ctx.exact = correctness.exact_results(ctx.world, ctx.configs, situation=opts.situation,
                                          max_states=opts.markov_max_states,
                                          max_seconds=opts.markov_max_seconds)
    for k, s in ctx.stats.items():
        e = ctx.exact["results"].get(k, {}).get("exact")
        s["exact_loops"] = e["expected_loops"] if e and isinstance(
            e["expected_loops"], float) else None
    figures.search_time_figure(list(ctx.stats.values()), images / "search-time.png",
                               situation=opts.situation, map_name=ctx.search_map.name)


def player_robots(robots: Sequence[int]) -> int:
    """The robot count whose runs get a player: the smallest above 1, else the largest."""
    return min((m for m in robots if m > 1), default=max(robots))


def _players(ctx: Context, tmp: Path) -> None:
    """players/<alg>-<m>.html: one player per algorithm (seed 0), or why there is none."""
    if not ctx.runs:
        return
    from trisearch.plotting.movie import movie_from_result
    from trisearch.plotting.player import write_player

    m = player_robots(ctx.opts.robots)
    (tmp / "players").mkdir()
    minx, miny, maxx, maxy = ctx.search_map.area.bounds
    height = int(720 * (maxy - miny) / max(maxx - minx, 1e-9)) + 170
    va = sorted(ctx.world.V_a)
    for alg in ctx.opts.algorithms:
        run = ctx.runs[(alg, m)][0]
        entry: dict[str, Any] = {
            "algorithm": alg, "robots": m, "loops": run.loops, "height": height,
            "file": f"players/{alg}-{m}.html",
            "command": f"trisearch run {ctx.map_arg} --algorithm {alg} --robots {m} "
                       f"--situation {ctx.opts.situation} --seed 0{ctx.par_sp} --trace "
                       f"run.jsonl && trisearch replay run.jsonl --html player.html"}
        try:
            movie = movie_from_result(run, ctx.search_map, accessible=va)
            entry["bytes"] = write_player(movie, ctx.search_map, tmp / entry["file"])
        except InputError as exc:  # over the size cap: say so on the page
            entry["omitted"] = str(exc)
        ctx.players.append(entry)
