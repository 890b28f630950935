"""A self-contained HTML player of a run: one file, a canvas, inline script, no network.

Play, pause, step a loop back or forward, a loop slider and a speed choice; robots drawn as
discs of radius r_rob *to scale* with a heading tick; their sensing range r_so and
communication range r_c drawn when ticked; the vertices visited so far filling in; targets
lighting up when found.  Between loop starts the robots move in continuous time along the
§3.3 profiles of :mod:`trisearch.algorithm.motion` (choose for t_c, rotate, translate with a
trapezoidal or triangular velocity profile), re-implemented in the page's script from the
recorded rotation and translation times, so a near miss can be watched.

The page exposes ``window.trisearchPlayer`` (``step(n)``, ``seek(loop)``, ``play()``,
``pause()``, ``state()``, ``poseAt(robot, loop, t)``) for tests.

Example
-------
>>> from trisearch.algorithm import simulate
>>> from trisearch.maps import load_builtin
>>> from trisearch.plotting.movie import movie_from_result
>>> m = load_builtin("paper-fig1")
>>> html_text = player_html(movie_from_result(simulate(m, robots=2, max_loops=3), m), m)
>>> "<canvas" in html_text and "http" not in html_text.split("<script>")[1]
True
"""

from __future__ import annotations

import html
import re
from pathlib import Path
from typing import Any

from shapely.geometry import Polygon

from trisearch.errors import InputError
from trisearch.io.escape import script_json, valid_text
from trisearch.io.limits import bounded
from trisearch.maps.model import SearchMap
from trisearch.plotting.movie import Movie

__all__ = ["KIND_CODES", "MAX_ROBOT_LOOPS", "player_data", "player_html", "write_player"]

#: Largest robots x loops a player holds (about 25 bytes each in the page).
MAX_ROBOT_LOOPS = 400_000
#: Kind of step -> the small integer stored in the page.
KIND_CODES = {"explore": 0, "visited": 1, "bfs": 2, "wait": 3, "other": 4, "step": 5,
              "failed": 6}


def _rings(poly: Polygon) -> list[list[list[float]]]:
    rings = [poly.exterior, *poly.interiors]
    return [[[round(x, 3), round(y, 3)] for x, y in r.coords] for r in rings]


def _polygons(geom: Any) -> list[Polygon]:
    if geom.is_empty:
        return []
    if geom.geom_type == "Polygon":
        return [geom]
    return [g for part in getattr(geom, "geoms", ()) for g in _polygons(part)]


def player_data(movie: Movie, search_map: SearchMap, *,
                max_robot_loops: int = MAX_ROBOT_LOOPS) -> dict[str, Any]:
    """The JSON the page's script draws (vertices numbered once; steps as indices)."""
    n = len(movie.loops) * movie.robots
    if n > max_robot_loops:
        raise InputError(f"player: {len(movie.loops)} loops x {movie.robots} robots = {n} "
                         f"robot-loops exceed the cap of {max_robot_loops}; replay a shorter "
                         f"run (--max-loops) or use --animate with a stride")
    index: dict[tuple[int, int], int] = {}

    def vid(v: tuple[int, int]) -> int:
        if v not in index:
            index[v] = len(index)
        return index[v]

    pos = [[vid(v) for v in f.positions] for f in movie.loops]
    ch = [[vid(v) for v in f.choices] for f in movie.loops]
    final = [vid(v) for v in movie.final_positions]
    acc = [vid(v) for v in movie.accessible]
    verts = [[round(x, 4), round(y, 4)] for x, y in movie.grid.points(list(index))] \
        if index else []
    p = movie.params
    return {
        "title": f"{movie.map_name}: {movie.algorithm.upper()}, {movie.robots} robot"
                 f"{'s' if movie.robots != 1 else ''}, situation "
                 f"{'I' if movie.situation == 1 else 'II'}, seed {movie.seed}",
        "bounds": [round(b, 3) for b in search_map.area.bounds],
        "area": _rings(search_map.area),
        "obstacles": [_rings(q) for ob in search_map.obstacles for q in _polygons(ob)],
        "vertices": verts, "accessible": acc, "final": final,
        "targets": [[round(x, 3), round(y, 3)] for x, y in movie.targets],
        "found": [[int(f["target"]), int(f["loop"]), int(f.get("robot", -1))]
                  for f in movie.found if "target" in f and "loop" in f
                  and 0 <= int(f["target"]) < len(movie.targets)],
        "robots": movie.robots, "r_rob": p.r_rob, "r_so": p.r_so, "r_c": p.r_c,
        "r_st": p.r_st, "t_c": p.t_c, "a": p.a,
        "limits": [p.omega_max, p.alpha_max, p.v_max, p.acc_max],
        "start": [round(f.start_time, 4) for f in movie.loops],
        "dur": [round(f.duration, 6) for f in movie.loops],
        "pos": pos, "ch": ch,
        "rot": [[round(m.t_rot, 6) for m in f.moves] for f in movie.loops],
        "tr": [[round(m.t_trans, 6) for m in f.moves] for f in movie.loops],
        "kind": [[KIND_CODES.get(k, 4) for k in f.kinds] for f in movie.loops],
    }


def player_html(movie: Movie, search_map: SearchMap, *,
                max_robot_loops: int = MAX_ROBOT_LOOPS) -> str:
    """The whole page (a string); raises :class:`InputError` over the size cap."""
    payload = player_data(movie, search_map, max_robot_loops=max_robot_loops)
    try:  # JSON safe inside <script>: no '</script>' or '<!--' can end or stall it
        data = script_json(payload)
    except ValueError:
        raise InputError(f"player: the run of {bounded(movie.map_name, 60)} holds a number "
                         f"that is not finite (NaN or infinity); nothing written") from None
    title = html.escape(f"trisearch replay: {movie.map_name}")
    parts = {"__TITLE__": title, "__STYLE__": _STYLE, "__SCRIPT__": _script(),
             "__DATA__": data}  # one pass: a name holding "__DATA__" is not substituted
    return valid_text(re.sub("__(?:TITLE|STYLE|SCRIPT|DATA)__", lambda m: parts[m.group()],
                             _PAGE))


def _script() -> str:
    return (Path(__file__).with_name("player.js")).read_text(encoding="utf-8")


def write_player(movie: Movie, search_map: SearchMap, path: str | Path, *,
                 max_robot_loops: int = MAX_ROBOT_LOOPS, flag: str = "--html") -> int:
    """Write the player to ``path`` atomically (a link, FIFO or read-only file there is
    refused, :func:`trisearch.io.atomic_write`); return its size in bytes."""
    from trisearch.io import atomic_write

    text = player_html(movie, search_map, max_robot_loops=max_robot_loops)
    atomic_write(path, text, flag=flag)
    return len(text.encode("utf-8"))


_PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>__TITLE__</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>__STYLE__</style></head>
<body>
<div id="player">
<div id="title"></div>
<canvas id="view" width="720" height="560" aria-label="the run, drawn to scale"></canvas>
<div class="bar">
<button id="back" title="one loop back">&#9664;&#9646;</button>
<button id="play" title="play / pause">&#9654; play</button>
<button id="fwd" title="one loop forward">&#9646;&#9654;</button>
<input id="slider" type="range" min="0" max="0" step="1" value="0" aria-label="loop">
<span id="label"></span>
</div>
<div class="bar">
<label>speed <select id="speed"><option value="0.5">0.5</option><option value="1">1</option>
<option value="2" selected>2</option><option value="5">5</option><option value="20">20</option>
</select> loops/s</label>
<label><input id="sense" type="checkbox"> sensing range r_so</label>
<label><input id="comm" type="checkbox"> communication range r_c</label>
<label><input id="trail" type="checkbox" checked> last steps</label>
</div>
<div id="legend"></div>
</div>
<script id="run-data" type="application/json">__DATA__</script>
<script>__SCRIPT__</script>
</body></html>
"""

_STYLE = """
body{font:14px system-ui,sans-serif;margin:8px;color:#222;background:#fff}
#player{max-width:760px}#title{font-weight:600;margin:4px 0}
canvas{border:1px solid #bbb;max-width:100%;height:auto;display:block}
.bar{display:flex;flex-wrap:wrap;gap:8px;align-items:center;margin:6px 0}
#slider{flex:1;min-width:160px}#label{font-variant-numeric:tabular-nums;min-width:18em}
#legend{font-size:12px;color:#444}#legend span{display:inline-block;margin-right:12px}
#legend i{display:inline-block;width:10px;height:10px;border-radius:50%;margin-right:3px;
vertical-align:middle;border:1px solid #333}
"""
