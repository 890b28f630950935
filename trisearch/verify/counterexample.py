"""Counterexample reports: everything needed to see and replay a failing property.

``write_counterexample`` makes ``<root>/<property>-<short hash>/`` holding

* ``map.geojson`` (the shrunk map), ``params.toml``, ``run.json`` (property, algorithm, robots,
  situation, seed, the failure messages),
* ``trace.jsonl`` (the run, loop by loop), ``picture.png`` (the routes up to the moment of
  failure, the robots drawn to scale at that moment), ``player.html`` (the run in the HTML
  player of :mod:`trisearch.plotting.player`: step to the failing loop and watch it),
* ``README.md`` saying what failed and the one command that replays it:
  ``trisearch replay DIR``.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from trisearch.algorithm.faults import NO_FAULTS, Faults
from trisearch.algorithm.loop import RunResult, simulate
from trisearch.algorithm.trace import write_trace
from trisearch.errors import InputError
from trisearch.maps.geojson import dump_geojson, load_geojson, to_geojson
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["Counterexample", "load_counterexample", "write_counterexample"]


@dataclass(frozen=True)
class Counterexample:
    """A stored counterexample, as read back from its directory."""

    directory: Path
    property: str
    search_map: SearchMap
    params: Params
    algorithm: str
    robots: int
    situation: int
    seed: int
    failures: tuple[str, ...]
    faults: Faults = NO_FAULTS
    max_loops: int | None = None

    def rerun(self) -> RunResult:
        """Run the same search again (same map, parameters, algorithm, seed, faults, cap)."""
        return simulate(self.search_map, self.params, algorithm=self.algorithm,
                        robots=self.robots, situation=self.situation, seed=self.seed,
                        faults=self.faults, max_loops=self.max_loops)


def write_counterexample(root: str | Path, prop: str, search_map: SearchMap, params: Params,
                         result: RunResult, failures: list[str], *, algorithm: str,
                         seed: int, name: str | None = None,
                         shown_root: str | Path | None = None) -> Path:
    """Write the report directory (atomically: built aside, then renamed) and return it.

    The directory is ``<root>/<name or prop>-<short hash>``; with no ``failures`` it records a
    case on which the property holds (e.g. the worst case a search found).  ``shown_root`` is
    where the directory will be read from (its README's replay command names it there), when
    ``root`` is a build directory moved into place later (default ``root``)."""
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    faults = getattr(result, "faults", NO_FAULTS)
    key = [to_geojson(search_map), params.to_dict(), algorithm, result.robots,
           result.situation, seed]
    if faults.active:
        key += [faults.to_dict(), result.max_loops]
    key = json.dumps(key, sort_keys=True, default=str)
    short = hashlib.sha256(key.encode()).hexdigest()[:8]
    final = root / f"{name or prop}-{short}"
    tmp = Path(tempfile.mkdtemp(prefix=f".{prop}-", dir=root))
    try:
        dump_geojson(search_map, tmp / "map.geojson")
        (tmp / "params.toml").write_text(params.to_toml())
        run = {"property": prop, "algorithm": algorithm, "robots": result.robots,
               "situation": result.situation, "seed": seed, "failures": failures,
               "loops": result.loops, "terminated": result.terminated}
        run["max_loops"] = result.max_loops  # the cap it ran with (replay uses the same)
        if faults.active:
            run.update(faults=faults.to_dict())
        (tmp / "run.json").write_text(json.dumps(run, indent=1))
        write_trace(result, tmp / "trace.jsonl")
        _picture(search_map, result, failures, tmp / "picture.png")
        _player(search_map, result, tmp / "player.html")
        shown = Path(shown_root) / final.name if shown_root is not None else final
        (tmp / "README.md").write_text(_readme(prop, run, shown))
        os.chmod(tmp, 0o755)
        for f in tmp.iterdir():
            os.chmod(f, 0o644)
        if final.exists():
            shutil.rmtree(final)
        tmp.rename(final)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
    return final


def failing_loop(failures: list[str]) -> int | None:
    """The loop number named by the first failure message ("loop K: ..."), if any."""
    for f in failures:
        m = re.search(r"loop (\d+)", f)
        if m:
            return int(m.group(1))
    return None


def _picture(search_map: SearchMap, result: RunResult, failures: list[str], path: Path) -> None:
    """The routes up to the moment of failure, the robots drawn to scale at that moment."""
    from matplotlib.patches import Circle

    from trisearch.plotting.mapview import draw_map, new_figure, save_figure

    k = failing_loop(failures)
    last = len(result.paths[0]) - 1
    k = last if k is None else max(0, min(k, last))
    fig, ax = new_figure(search_map)
    draw_map(ax, search_map, None)
    colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
    r_rob = result.params.r_rob
    for i, path_i in enumerate(result.paths):
        pts = [result.grid.point(v) for v in path_i[: k + 1]]
        c = colours[i % len(colours)]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=c, linewidth=1.2,
                label=f"robot {i}")
        x, y = pts[-1]
        ax.add_patch(Circle((x, y), r_rob, color=c, alpha=0.5, zorder=8))
    ax.set_title(f"fails at loop {k}: {failures[0][:90]}" if failures else f"loop {k}",
                 fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    save_figure(fig, path)


def _player(search_map: SearchMap, result: RunResult, path: Path) -> None:
    """player.html: the run in the HTML player (left out when over the player's size cap)."""
    from trisearch.plotting.movie import movie_from_result
    from trisearch.plotting.player import write_player

    try:
        write_player(movie_from_result(result, search_map), search_map, path)
    except InputError:
        pass


def _readme(prop: str, run: dict[str, Any], final: Path) -> str:
    shown = final.as_posix()
    if final.is_absolute():
        try:
            shown = final.relative_to(Path.cwd()).as_posix()
        except ValueError:
            pass
    title = "Counterexample" if run["failures"] else "A case on which it holds"
    lines = [f"# {title}: `{prop}`", "",
             f"Algorithm `{run['algorithm']}`, {run['robots']} robot(s), situation "
             f"{run['situation']}, seed {run['seed']}: {run['loops']} loops, "
             f"terminated {run['terminated']}.", ""]
    if run["failures"]:
        lines += ["What failed:", ""] + [f"- {f}" for f in run["failures"]]
    else:
        lines += ["The property holds here (kept as the most extreme case a search found)."]
    lines += ["", "Replay it (re-runs the search from `map.geojson`, `params.toml` and the seed,",
              "checks it against `trace.jsonl`, and checks the property again):", "",
              "```", f"trisearch replay {shown}", "```", "",
              "Files: `map.geojson` (the shrunk map), `params.toml`, `run.json`, `trace.jsonl`,"
              " `picture.png` (the routes up to the failing loop, robots to scale), `player.html`"
              " (open it in a browser: play, step to the failing loop, watch the robots move).",
              ""]
    return "\n".join(lines)


def load_counterexample(directory: str | Path) -> Counterexample:
    """Read a report directory written by :func:`write_counterexample`."""
    d = Path(directory)
    if not (d / "run.json").is_file():
        raise InputError(f"{d}: not a counterexample directory (no run.json)")
    try:
        run = json.loads((d / "run.json").read_text())
    except json.JSONDecodeError as exc:
        raise InputError(f"{d / 'run.json'}: not valid JSON ({exc.msg})") from None
    faults = Faults.from_dict(run.get("faults"), source=f"{d / 'run.json'}: faults")
    cap = run.get("max_loops")
    if cap is not None and (isinstance(cap, bool) or not isinstance(cap, int)
                            or not 1 <= cap <= 10**9):
        raise InputError(f"{d / 'run.json'}: 'max_loops' must be an integer in [1, 10**9]")
    return Counterexample(d, run["property"], load_geojson(d / "map.geojson"),
                          Params.from_toml(d / "params.toml"), run["algorithm"],
                          int(run["robots"]), int(run["situation"]), int(run["seed"]),
                          tuple(run.get("failures", ())), faults, cap)
